# expect: 4:1 (file) YAML syntax error: found character '\t' that cannot start any token
schema_version: 1
model:
	type: RollingDisc
