# expect: 9:70 sweep.set.wheel_r division by zero
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
sweep: {compute: eigenvalues, speeds: '0:1:1', grid: {a: [1]}, set: {wheel_r: 'a/0'}}
