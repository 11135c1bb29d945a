# yaml-language-server: $schema=../schemas/brim-model.schema.json
# GENERATED; do not edit, rerun:
#   python benchmarks/paper_legs.py models/paper_lane_change_5.yaml --write benchmarks/paper_lane_change_5_paper_legs.yaml
# models/paper_lane_change_5.yaml with the legs lumped as the SymBRiM paper's src/model.py does
# (mechmotum/brim-bmd-2023-paper, "Include missing rider mass into the rear frame"):
# the pelvis without lumped legs; both legs' mass added to the rear frame's, the
# rear frame's mass centre left where it was; the legs' inertia about that mass
# centre (the left leg twice, hanging from the hips' midpoint, posed with the foot
# on the bottom bracket) plus 2 m (|o|^2 1 - o o) per leg body with o = hip_width
# * rear y (the paper's lateral offset: the whole hip width); only ixx, iyy, izz
# and izx change. Numbers from benchmarks/paper_legs.py with brim_cli's own leg
# model; they equal those of the paper's model.py run at brim a9e0d26 (1e-9).
schema_version: 1
description: BMD 2023 paper, problem 5 - Browser with Jason, legs lumped into the rear frame as the paper's model.py does.
model:
  type: BicycleRider
  name: bicycle_rider
  bicycle:
    type: WhippleBicycle
    name: bicycle
    ground: {type: FlatGround, name: ground}
    rear_frame: {type: RigidRearFrame, name: rear_frame}
    front_frame: {type: RigidFrontFrame, name: front_frame}
    rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
    front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
    rear_tire: {type: NonHolonomicTire, name: rear_tire}
    front_tire: {type: NonHolonomicTire, name: front_tire}
  rider:
    type: Rider
    name: rider
    pelvis: {type: PlanarPelvis, name: pelvis, lumped_legs: false}
    torso: {type: PlanarTorso, name: torso}
    left_arm: {type: PinElbowStickLeftArm, name: left_arm}
    right_arm: {type: PinElbowStickRightArm, name: right_arm}
    sacrum: {type: FixedSacrum, name: sacrum}
    left_shoulder: {type: FlexRotLeftShoulder, name: left_shoulder}
    right_shoulder: {type: FlexRotRightShoulder, name: right_shoulder}
  seat:                         # the paper turns the seat about the rear wheel axis only
    type: FixedSeat
    name: seat
    symbols: {yaw: 0, roll: 0}
  hand_grips: {type: HolonomicHandGrips, name: hand_grips}
gravity: {symbol: g, value: 9.81}
loads:
  # The paper's pedal torque T_p: -T_p * rear_wheel.rotation_axis on the rear wheel alone
  # (no reaction on the rear frame); positive drives the bicycle forward (Moore's forward
  # rolling rear wheel turns negatively, bicycle_u6 < 0).
  - type: torque
    frame: rear_wheel.frame
    axis: -rear_wheel.rotation_axis
    magnitude: drive_torque
actuators:
  # The paper's steer torque T_s: on the front frame about the steer axis, reacted by the
  # rear frame (models/whipple_tutorial.yaml has target and reaction the other way round,
  # so its steer_torque is the negative of this one).
  - type: torque
    magnitude: steer_torque
    axis: rear_frame.steer_hub.axis
    target: front_frame.steer_hub.frame
    reaction: rear_frame.steer_hub.frame
parameters:
  - bicycle: Browser
    rider: Jason
  - values:
      # The paper's alpha = -(lam + somersault) - 0.125 for the Browser: lam = 0.399680398707
      # (BrowserBenchmark.txt), somersault = 0.175 (JasonBrowserYeadonCFG.txt), and 0.125
      # more for the bent arms. FixedSeat's pitch is that rotation about the rear frame's
      # y axis (= the rear wheel axis), with yaw and roll 0.
      seat_pitch: -(0.399680398707 + 0.175) - 0.125
  - values:              # the paper's legs in the rear frame
      rear_frame_body_mass: 44.52943340490832
      rear_frame_ixx: 4.582574194093709
      rear_frame_iyy: 5.873227661725079
      rear_frame_izz: 3.4629025230329726
      rear_frame_izx: 1.3773268925036
simulation:
  duration: 3.6
  initial_conditions:
    forward_speed: 5.0138           # sqrt(18^2 + 1^2) / 3.6 m/s
    bicycle_q3: 0.055499            # atan(1 / 18): along the diagonal
    left_arm_q_elbow_flexion: 0.7           # guesses for the arms on the grips
    right_arm_q_elbow_flexion: 0.7
    left_shoulder_q_flexion: 0.5
    right_shoulder_q_flexion: 0.5
    left_shoulder_q_rotation: -0.6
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
    left_shoulder_q_flexion: [-1.5, 1.5]
    left_shoulder_q_rotation: [-1.5, 1.5]
    left_arm_q_elbow_flexion: [0, 3]
    left_shoulder_u_flexion: [-10, 10]
    left_shoulder_u_rotation: [-10, 10]
    left_arm_u_elbow_flexion: [-10, 10]
    right_shoulder_q_flexion: [-1.5, 1.5]
    right_shoulder_q_rotation: [-1.5, 1.5]
    right_arm_q_elbow_flexion: [0, 3]
    right_shoulder_u_flexion: [-10, 10]
    right_shoulder_u_rotation: [-10, 10]
    right_arm_u_elbow_flexion: [-10, 10]
    drive_torque: [-20, 20]
    steer_torque: [-20, 20]
  constraints:
    - node: 1                       # the first node the inputs act on under backward Euler
      values: {bicycle_q1: 0, bicycle_q2: 0, bicycle_q3: 0, bicycle_q4: 0, bicycle_q6: 0,
               bicycle_q7: 0, bicycle_q8: 0}
    - at: end
      values: {bicycle_q1: 18, bicycle_q2: 1, bicycle_q3: 0, bicycle_q4: 0, bicycle_q7: 0}
