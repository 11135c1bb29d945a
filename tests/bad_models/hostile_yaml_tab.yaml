# expect: 4:1 (file) YAML syntax error: found character that cannot start any token (a tab: YAML indents with spaces)
schema_version: 1
model:
	type: RollingDisc
