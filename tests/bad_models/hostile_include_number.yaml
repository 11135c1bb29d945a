# expect: 7:11 model.wheel.file an include names a model file: {file: other.yaml}
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {file: 12}
  tire: {type: InContactTire, name: tire}
