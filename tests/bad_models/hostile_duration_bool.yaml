# expect: 16:3 simulation.duration Input should be a valid number: YAML reads true as a boolean
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters:
  - values:
      wheel_mass: 1.23
      wheel_r: 0.45
      wheel_ixx: wheel_mass * wheel_r**2 / 4
      wheel_iyy: wheel_mass * wheel_r**2 / 2
simulation:
  duration: true
  output_step: 0.01
  initial_conditions:
    forward_speed: 2.0
    disc_u4: 0.2
