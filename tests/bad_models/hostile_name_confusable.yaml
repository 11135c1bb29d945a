# expect: 5:3 model.name 'dіsc' is not a valid name: use letters, digits and underscores, not starting with a digit
schema_version: 1
model:
  type: RollingDisc
  name: dіsc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
