# yaml-language-server: $schema=../schemas/brim-model.schema.json
# The uncontrolled benchmark bicycle (Meijaard et al. 2007) started with a roll rate at
# forward speeds from 1 to 8 m/s: 'brim sweep' simulates each and tells which fell.
# Inside the self-stable range (4.29 to 6.02 m/s) the roll dies out.
schema_version: 1
description: Benchmark Whipple bicycle, falls against forward speed.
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
  duration: 8.0
  initial_conditions:
    forward_speed: 5.0
    bicycle_u4: 0.5
  inputs:
    steer_T: {type: constant, value: 0}
  animation: {enabled: false}
sweep:
  compute: simulation
  grid:
    initial_conditions.forward_speed: {start: 1.0, stop: 8.0, count: 15}
