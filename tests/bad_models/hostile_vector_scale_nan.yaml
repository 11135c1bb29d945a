# expect: 23:71 simulation.animation.vectors[0].scale '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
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
  duration: 3.0
  output_step: 0.01
  initial_conditions:
    forward_speed: 2.0
    disc_u4: 0.2
  animation:
    vectors:
      - {point: tire.contact_point, direction: ground.frame.x, scale: .nan}
