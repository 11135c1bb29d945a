# expect: 7:11 model.wheel.file cannot read included file .: is a folder, not a file
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {file: .}
  tire: {type: InContactTire, name: tire}
