# expect: 9:104 simulation.animation.vectors[0].magnitude the constant power 9**387420489 is about 10**369693100, beyond 10**300: numbers in a
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
simulation: {duration: 1, animation: {vectors: [{point: tire.contact_point, direction: ground.frame.x, magnitude: 9**9**9**9}]}}
