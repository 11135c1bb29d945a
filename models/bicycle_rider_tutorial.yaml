# yaml-language-server: $schema=../schemas/brim-model.schema.json
# The SymBRiM tutorial's bicycle-rider (cells 8-21): the suspension bicycle of
# suspension_bicycle.yaml with an upper-body rider (flexion-rotation shoulders, pin
# elbows with torques) on a fixed seat with yaw and roll set to 0, hands on the grips,
# and the lateral disturbance force at the saddle.
schema_version: 1
description: Tutorial bicycle-rider with elbow torques.
model:
  type: BicycleRider
  name: bicycle_rider
  bicycle: {file: suspension_bicycle.yaml}
  rider:
    type: Rider
    name: rider
    pelvis: {type: PlanarPelvis, name: pelvis}
    torso: {type: PlanarTorso, name: torso}
    left_arm:
      type: PinElbowStickLeftArm
      name: left_arm
      load_groups: [{type: PinElbowTorque, name: left_elbow}]
    right_arm:
      type: PinElbowStickRightArm
      name: right_arm
      load_groups: [{type: PinElbowTorque, name: right_elbow}]
    sacrum: {type: FixedSacrum, name: sacrum}
    left_shoulder: {type: FlexRotLeftShoulder, name: left_shoulder}
    right_shoulder: {type: FlexRotRightShoulder, name: right_shoulder}
  seat:
    type: FixedSeat
    name: seat
    symbols: {yaw: 0, roll: 0}
  hand_grips: {type: HolonomicHandGrips, name: hand_grips}
gravity: {symbol: g, value: 9.81}
loads:
  - type: force
    point: rear_frame.saddle
    direction: rear_frame.wheel_hub.axis
    magnitude: disturbance
parameters:
  - bicycle: Browser
    rider: Jason
  - values:
      front_frame_d9: front_frame_d3
      front_frame_k: 19.4e3
      front_frame_c: 9e3
      seat_pitch: -0.7
simulation:                     # tutorial cells 27-31
  duration: 2.5
  initial_conditions:
    forward_speed: 3.0
    bicycle_u4: 0.3                         # roll rate
    left_arm_q_elbow_flexion: 0.7           # guesses for the arms on the grips
    right_arm_q_elbow_flexion: 0.7
    left_shoulder_q_flexion: 0.5
    right_shoulder_q_flexion: 0.5
    left_shoulder_q_rotation: -0.6
  inputs:
    disturbance: {type: expression, expression: "(30 + 30*t)*sin(2*pi*t)"}
    left_elbow_T: {type: proportional, signal: bicycle_u4, gain: -50, saturation: 10}
    right_elbow_T: {type: proportional, signal: bicycle_u4, gain: 50, saturation: 10}
  animation:
    vectors:
      - {point: rear_frame.saddle, direction: rear_frame.wheel_hub.axis,
         magnitude: disturbance, scale: 0.01, name: disturbance}
