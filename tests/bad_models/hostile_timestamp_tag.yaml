# expect: 9:14 description YAML tag 'tag:yaml.org,2002:timestamp' is not allowed: model files are plain data
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
description: !!timestamp 2001-12-14
