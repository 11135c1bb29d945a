# expect: 9:76 sweep.random.ranges.a expected at most 2 entries, not 3
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
sweep: {compute: eigenvalues, speeds: '0:1:1', random: {count: 2, ranges: {a: [1, 2, 3]}}}
