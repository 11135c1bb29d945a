# expect: 20:33 simulation.inputs.steer_T.expression unknown name 'os' (an expression reads t, coordinates, speeds, inputs and parameters)
schema_version: 1
model:
  type: WhippleBicycle
  name: bicycle
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
  load_groups:
    - {type: SteerTorque, name: steer}
parameters:
  - bicycle: Benchmark
simulation:
  duration: 1.0
  inputs:
    steer_T: {type: expression, expression: "-10 * bicycle_u4 - os"}
