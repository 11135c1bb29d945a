# expect: 5:3 model.name Input should be a valid string: YAML reads an empty value as null (no value); quote it
schema_version: 1
model:
  type: RollingDisc
  name:
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
