# expect: 19:33 simulation.inputs.steer_T.expression only the functions abs, acos, asin, atan, atan2, cos, cosh, exp, lane_change, log, max, min, sign,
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
simulation:
  duration: 1.0
  initial_conditions: {forward_speed: 5.0}
  inputs:
    steer_T: {type: expression, expression: "__import__('os').system('touch BRIM_PWNED')"}
