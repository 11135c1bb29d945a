# expect: 5:3 model.name Input should be a valid string: YAML reads 12 as a number; quote it ('12') to mean the
schema_version: 1
model:
  type: RollingDisc
  name: 12
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
