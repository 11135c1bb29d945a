# expect: 9:31 sweep.speeds an empty list of speeds
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
sweep: {compute: eigenvalues, speeds: [], grid: {wheel_mass: [1]}}
