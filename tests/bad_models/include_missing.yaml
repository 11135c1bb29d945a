# expect: 5:13 model.bicycle.file cannot read included file no_such_bicycle.yaml
schema_version: 1
model:
  type: BicycleRider
  bicycle: {file: no_such_bicycle.yaml}
  name: bicycle_rider
