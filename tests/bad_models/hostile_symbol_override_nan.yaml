# expect: 7:59 model.wheel.symbols.r '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel, symbols: {r: .nan}}
  tire: {type: InContactTire, name: tire}
