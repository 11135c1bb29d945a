# yaml-language-server: $schema=../schemas/brim-model.schema.json
# Problem 1 of the SymBRiM paper (Stienstra, Brockie and Moore, BMD 2023, Table 1): a lane
# change of the Whipple bicycle (Moore's convention, knife-edge wheels, non-holonomic tyres)
# with the Browser's parameters and no rider, driven by a rear-wheel torque and steered by a
# steer torque, found by direct collocation (docs/optimal_control.md).
schema_version: 1
description: SymBRiM paper lane change 1, Whipple bicycle with Browser parameters.
model:
  type: WhippleBicycle
  name: bicycle
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame, convention: moore}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
gravity: {symbol: g, value: 9.81}
loads:
  - type: torque                    # on the rear wheel only; positive drives forward
    frame: rear_wheel.frame
    axis: -rear_wheel.rotation_axis
    magnitude: drive_torque
actuators:
  - type: torque
    magnitude: steer_torque
    axis: rear_frame.steer_hub.axis
    target: front_frame.steer_hub.frame
    reaction: rear_frame.steer_hub.frame
parameters:
  - bicycle: Browser
simulation:                         # the initial guess: the paper's diagonal coast
  duration: 3.6
  initial_conditions:
    forward_speed: 5.0138           # sqrt(18^2 + 1^2) / 3.6 m/s
    bicycle_q3: 0.055499            # atan(1 / 18): along the diagonal
  inputs:
    drive_torque: {type: constant, value: 0}
    steer_torque: {type: constant, value: 0}
optimization:
  duration: 3.6
  nodes: 180
  collocation: backward_euler
  consistent_start: false           # as opty: the constraints at nodes 1..179 only
  inputs: [drive_torque, steer_torque]
  objective:
    - {type: tracking, name: path, signal: bicycle_q2,
       target: "lane_change(bicycle_q1, 7, 11, 1)", weight: 0.9975}
    - {type: effort, name: inputs, weight: 0.0025}
  bounds:
    bicycle_q1: [-0.1, 18.1]
    bicycle_q2: [-0.1, 1.1]
    bicycle_q3: [-1.5, 1.5]
    bicycle_q4: [-1.5, 1.5]
    bicycle_q5: [-1.5, 1.5]
    bicycle_q6: [-100, 100]
    bicycle_q7: [-1.5, 1.5]
    bicycle_q8: [-100, 100]
    bicycle_u1: [0, 10]
    bicycle_u2: [-10, 10]
    bicycle_u3: [-10, 10]
    bicycle_u4: [-10, 10]
    bicycle_u5: [-10, 10]
    bicycle_u6: [-20, 0]
    bicycle_u7: [-10, 10]
    bicycle_u8: [-20, 0]
    drive_torque: [-20, 20]
    steer_torque: [-20, 20]
  constraints:
    - node: 1                       # the first node the inputs act on under backward Euler
      values: {bicycle_q1: 0, bicycle_q2: 0, bicycle_q3: 0, bicycle_q4: 0, bicycle_q6: 0,
               bicycle_q7: 0, bicycle_q8: 0}
    - at: end
      values: {bicycle_q1: 18, bicycle_q2: 1, bicycle_q3: 0, bicycle_q4: 0, bicycle_q7: 0}
