# yaml-language-server: $schema=../schemas/brim-model.schema.json
# The SymBRiM tutorial's bicycle with fork suspension (cell 8), parametrized with the
# Browser; the suspension's stiffness, damping and position are not measured, so they
# are given here as in tutorial cell 21.
schema_version: 1
description: Carvallo-Whipple bicycle with a telescopic front suspension.
model:
  type: WhippleBicycle
  name: bicycle
  ground: {type: FlatGround, name: ground}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: SuspensionRigidFrontFrame, name: front_frame}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
parameters:
  - bicycle: Browser
  - values:
      front_frame_d9: front_frame_d3
      front_frame_k: 19.4e3
      front_frame_c: 9e3
