# yaml-language-server: $schema=../schemas/brim-model.schema.json
# The default Carvallo-Whipple bicycle of the SymBRiM tutorial (cells 2-5): Moore's
# convention, the wheel radii renamed Rr and Rf, a lateral disturbance force at the saddle
# and a steer torque between the rear and the front frame, parametrized with the Browser.
schema_version: 1
description: Default Whipple bicycle of the SymBRiM tutorial.
model:
  type: WhippleBicycle
  name: my_bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame, convention: moore}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel:
    type: KnifeEdgeWheel
    name: rear_wheel
    symbols: {r: Rr}
  front_wheel:
    type: KnifeEdgeWheel
    name: front_wheel
    symbols: {r: Rf}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
gravity: {symbol: g, value: 9.81}
loads:
  - type: force
    point: rear_frame.saddle
    direction: rear_frame.wheel_hub.axis
    magnitude: disturbance
actuators:
  - type: torque
    magnitude: steer_torque
    axis: rear_frame.steer_hub.axis
    target: rear_frame.steer_hub.frame
    reaction: front_frame.steer_hub.frame
parameters:
  - bicycle: Browser
    rider: Jason
simulation:                     # tutorial cells 22-26
  duration: 2.5
  initial_conditions:
    forward_speed: 3.0          # sets the rear wheel rate -3 / Rr and guesses the pitch
  inputs:
    disturbance: {type: expression, expression: "(30 + 30*t)*sin(2*pi*t)"}
    steer_torque: {type: proportional, signal: my_bike_u4, gain: -50, saturation: 10}
  animation:
    vectors:
      - {point: rear_frame.saddle, direction: rear_frame.wheel_hub.axis,
         magnitude: disturbance, scale: 0.01, name: disturbance}
