# expect: 10:5 parameters[0].parameter_set cannot use parameter set ./.yml: a parameter set is a YAML file (.yml or .yaml)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters:
  - parameter_set: ./.yml
