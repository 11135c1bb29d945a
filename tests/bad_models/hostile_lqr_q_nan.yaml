# expect: 9:68 simulation.inputs.x.q[1] '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
simulation: {duration: 1, inputs: {x: {type: lqr, speed: 1, q: [1, .nan]}}}
