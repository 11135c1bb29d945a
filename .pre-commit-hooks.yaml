# pre-commit hook (https://pre-commit.com): compare changed model files with their golden
# files. In a repository of model files, .pre-commit-config.yaml:
#
#   repos:
#     - repo: <URL of brim_cli>
#       rev: <tag or commit>
#       hooks:
#         - id: brim-check
#           files: ^models/.*\.(ya?ml|toml)$   # where your model files are
#
# See docs/check.md.
- id: brim-check
  name: brim check (model files against their golden files)
  description: Fails when the physics of a model file changed; 'brim check --update FILE' accepts the change.
  entry: brim check
  language: python
  files: \.(ya?ml|toml)$
  exclude: ^\.pre-commit-(config|hooks)\.yaml$
  pass_filenames: true
