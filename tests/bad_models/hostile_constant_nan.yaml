# expect: 19:38 simulation.inputs.steer_T.value '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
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
    steer_T: {type: constant, value: .nan}
