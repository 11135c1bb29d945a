# expect: 9:14 description YAML tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed: model files
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
description: !!python/object/apply:os.system ['touch BRIM_PWNED']
