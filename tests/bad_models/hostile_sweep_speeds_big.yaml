# expect: 9:31 sweep.speeds '0:1e300:1e-300' gives too many speeds
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
sweep: {compute: eigenvalues, speeds: '0:1e300:1e-300', grid: {wheel_mass: [1]}}
