# expect: 10:5 parameters[0].parameter_set parameter set hostile_parameter_set_nan.yml cannot be used: values.rR: '.nan' is not a
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters:
  - parameter_set: hostile_parameter_set_nan.yml
