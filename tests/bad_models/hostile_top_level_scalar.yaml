# expect: 1:1 (file) a model file is a mapping with 'schema_version' and 'model'
just some text
