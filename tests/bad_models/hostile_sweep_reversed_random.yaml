# expect: 20:14 sweep.random.ranges.wheel_r the range of 'wheel_r' is reversed: [0.5, 0.3]; write [0.3, 0.5] (low, high)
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
  random:
    count: 10
    ranges: {wheel_r: [0.5, 0.3]}
