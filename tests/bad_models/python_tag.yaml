# expect: 14:5 loads[0] YAML tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
loads:
  - !!python/object/apply:os.system ["touch BRIM_PWNED"]
