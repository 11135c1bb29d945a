# expect: 9:14 parameters[0] a parameter entry has one of the keys 'bicycle', 'parameter_set' or 'values'
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters: [null]
