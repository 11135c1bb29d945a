# expect: 9:5 model.wheel.<< YAML merge keys ('<<:') are not supported: write the keys out, or use an alias for a
base: &base {type: KnifeEdgeWheel}
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel:
    <<: *base
    name: wheel
  tire: {type: InContactTire, name: tire}
