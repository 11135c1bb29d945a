# expect: 11:7 parameters[0].values.wheel_mass only the functions abs, acos, asin, atan, atan2, cos, cosh, exp, lane_change, log, max, min, sign,
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters:
  - values:
      wheel_mass: '(lambda: 1)()'
      wheel_r: 0.45
      wheel_ixx: wheel_mass * wheel_r**2 / 4
      wheel_iyy: wheel_mass * wheel_r**2 / 2
