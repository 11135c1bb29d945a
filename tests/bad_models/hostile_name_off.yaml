# expect: 5:3 model.name Input should be a valid string: YAML reads off as false (a boolean); quote it ('off') to
schema_version: 1
model:
  type: RollingDisc
  name: off
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
