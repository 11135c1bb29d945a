# expect: 8:9 model.tire.type type 'KnifeEdgeWheel' does not fit here; types that fit: InContactTire, NonHolonomicTire
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: &w {type: KnifeEdgeWheel, name: wheel}
  tire: *w
