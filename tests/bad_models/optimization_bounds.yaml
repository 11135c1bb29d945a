# expect: 25:5 optimization.bounds.bike_q1 the lower bound 20 is above the upper bound 0
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame, convention: moore}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
actuators:
  - {type: torque, magnitude: steer_torque, axis: rear_frame.steer_hub.axis,
     target: front_frame.steer_hub.frame, reaction: rear_frame.steer_hub.frame}
parameters:
  - bicycle: Browser
optimization:
  duration: 3.6
  nodes: 50
  objective:
    - {type: tracking, signal: bike_q2, target: "lane_change(bike_q1, 7, 11, 1)"}
    - {type: effort, weight: 0.0025}
  bounds:
    bike_q1: [20, 0]
