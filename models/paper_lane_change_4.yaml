# yaml-language-server: $schema=../schemas/brim-model.schema.json
# Problem 4 of the SymBRiM paper (Stienstra, Brockie and Moore, BMD 2023, Table 1): a lane
# change of the Whipple bicycle (Moore's convention, knife-edge wheels, non-holonomic tyres)
# with the Fisher's parameters, no rider and a telescopic front suspension at the softest
# settings the paper cites (k = 19.4 kN/m, c = 9 kN s/m, d9 = d3 / 2), driven by a rear-wheel torque and steered by a
# steer torque, found by direct collocation (docs/optimal_control.md).
schema_version: 1
description: SymBRiM paper lane change 4, Fisher bicycle with a soft front suspension.
model:
  type: WhippleBicycle
  name: bicycle
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame, convention: moore}
  front_frame: {type: SuspensionRigidFrontFrame, name: front_frame}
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
  - bicycle: Fisher
  - values:
      front_frame_d9: front_frame_d3 / 2
      front_frame_k: 19.4e3
      front_frame_c: 9e3
simulation:                         # the initial guess: the paper's diagonal coast
  duration: 3.6
  initial_conditions:
    forward_speed: 5.0138           # sqrt(18^2 + 1^2) / 3.6 m/s
    bicycle_q3: 0.055499            # atan(1 / 18): along the diagonal
    front_frame_q: 0.0018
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
    front_frame_q: [-0.2, 0.2]
    front_frame_u: [-10, 10]
    drive_torque: [-20, 20]
    steer_torque: [-20, 20]
  constraints:
    - node: 1                       # the first node the inputs act on under backward Euler
      values: {bicycle_q1: 0, bicycle_q2: 0, bicycle_q3: 0, bicycle_q4: 0, bicycle_q6: 0,
               bicycle_q7: 0, bicycle_q8: 0,
               front_frame_q: 0.0018, front_frame_u: 0}   # the suspension at rest, as the paper
    - at: end
      values: {bicycle_q1: 18, bicycle_q2: 1, bicycle_q3: 0, bicycle_q4: 0, bicycle_q7: 0}
