# expect: 7:58 model.wheel.symbols alias *w refers to a value that contains it (a recursive alias)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: &w {type: KnifeEdgeWheel, name: wheel, symbols: *w}
  tire: {type: InContactTire, name: tire}
