# expect: 7:11 model.wheel.file included file hostile_parameter_set_text.yml is not a model file: it has no 'model' key
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {file: hostile_parameter_set_text.yml}
  tire: {type: InContactTire, name: tire}
