# expect: 9:65 loads[0].magnitude expected a number or an expression, not [1]
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
loads: [{type: torque, frame: wheel.frame, axis: wheel.frame.x, magnitude: [1]}]
