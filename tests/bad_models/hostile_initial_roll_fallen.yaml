# expect: 19:44 simulation.initial_conditions.bicycle_q4 the initial roll bicycle_q4 = 1.2 rad is past the fall limit of 1 rad: the bicycle would start fallen (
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
  initial_conditions: {forward_speed: 5.0, bicycle_q4: 1.2}
  inputs:
    steer_T: {type: constant, value: 0}
