# expect: 7:56 model.wheel.symbols.r the constant power 9**387420489 is about 10**369693100, beyond 10**300: numbers in a
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel, symbols: {r: 9**9**9**9}}
  tire: {type: InContactTire, name: tire}
