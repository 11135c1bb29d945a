# expect: 12:7 parameters[0].values.wheel_r division by zero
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
      wheel_r: 1/0
      wheel_ixx: wheel_mass * wheel_r**2 / 4
      wheel_iyy: wheel_mass * wheel_r**2 / 2
