# expect: 7:11 model.wheel.file included file hostile_yaml_tab.yaml cannot be used: (file): YAML syntax error: found
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {file: hostile_yaml_tab.yaml}
  tire: {type: InContactTire, name: tire}
