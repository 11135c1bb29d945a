# expect: 21:5 simulation.inputs.steer_torque 'steer_torque' is not an input of the model; did you mean 'steer_T'? (inputs: steer_T)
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
    steer_T: {type: constant, value: 0}
    steer_torque: {type: constant, value: 1}
