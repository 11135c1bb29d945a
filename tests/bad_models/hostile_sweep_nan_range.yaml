# expect: 19:25 sweep.grid.wheel_mass.start '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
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
    wheel_mass: {start: .nan, stop: 2, count: 10}
