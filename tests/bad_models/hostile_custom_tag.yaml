# expect: 5:9 model.name YAML tag '!custom' is not allowed: model files are plain data
schema_version: 1
model:
  type: RollingDisc
  name: !custom disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
