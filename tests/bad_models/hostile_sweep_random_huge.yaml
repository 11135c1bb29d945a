# expect: 19:5 sweep.grid.wheel_mass the sweep has 1e+10 points, more than the limit of 100000 (fewer values, or allow more: brim sweep --max-points N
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
    wheel_mass: {start: 1, stop: 2, count: 100000}
  random:
    count: 100000
    ranges: {wheel_r: [0.3, 0.5]}
