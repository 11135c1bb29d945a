# expect: 20:5 simulation.initial_conditions.bicycle_u44 'bicycle_u44' is not a coordinate or speed of the model; did you mean 'bicycle_u4'
schema_version: 1
description: Benchmark Whipple bicycle (Meijaard et al. 2007).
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
simulation:
  duration: 1.0
  initial_conditions:
    forward_speed: 5.0
    bicycle_u44: 0.5
  inputs: {steer_T: {type: constant, value: 0}}
