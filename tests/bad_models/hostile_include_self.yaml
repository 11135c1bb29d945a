# expect: 7:11 model.wheel.file include cycle: hostile_include_self.yaml -> hostile_include_self.yaml
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {file: hostile_include_self.yaml}
  tire: {type: InContactTire, name: tire}
