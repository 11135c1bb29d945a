# yaml-language-server: $schema=../schemas/brim-model.schema.json
# A knife-edge disc rolling without slip on flat ground; the tyre also computes the
# normal force. Values of oracles 5: m = 1.23, r = 0.45, ixx = izz = m r^2/4, iyy = m r^2/2.
schema_version: 1
description: Rolling disc with its contact normal force.
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire:
    type: InContactTire
    name: tire
    no_lateral_slip: true
    no_longitudinal_slip: true
parameters:
  - values:
      wheel_mass: 1.23
      wheel_r: 0.45
      wheel_ixx: wheel_mass * wheel_r**2 / 4
      wheel_iyy: wheel_mass * wheel_r**2 / 2
simulation:
  duration: 3.0
  initial_conditions:
    forward_speed: 2.0
    disc_u4: 0.2
