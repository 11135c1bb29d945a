# expect: 11:19 parameters[0].values.wheel_mass '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters:
  - values:
      wheel_mass: .nan
      wheel_r: 0.45
      wheel_ixx: wheel_mass * wheel_r**2 / 4
      wheel_iyy: wheel_mass * wheel_r**2 / 2
