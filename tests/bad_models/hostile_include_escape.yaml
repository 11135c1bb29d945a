# expect: 7:11 model.wheel.file included file ../../../../../../../../etc/passwd cannot be used: (file): unknown file
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {file: ../../../../../../../../etc/passwd}
  tire: {type: InContactTire, name: tire}
