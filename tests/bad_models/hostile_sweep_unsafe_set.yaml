# expect: 21:5 sweep.set.wheel_r only the functions abs, acos, asin, atan, atan2, cos, cosh, exp, lane_change, log, max, min, sign,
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
sweep:
  compute: eigenvalues
  speeds: 0:10:1
  grid:
    wheel_mass: [1, 2]
  set:
    wheel_r: "__import__('os').system('touch BRIM_PWNED')"
