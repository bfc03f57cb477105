# pre-commit hooks of fgs-verify (https://pre-commit.com). In a project's
# .pre-commit-config.yaml:
#
#   repos:
#     - repo: https://github.com/<owner>/fgs-verify
#       rev: <tag or commit>
#       hooks:
#         - id: fgs-verify-validate
#
# The hook installs fgs-verify into its own virtualenv and runs `fgs-verify validate` on the
# whole project whenever a requirement, verification case, model or trade file changes; a
# commit with a broken spec is refused with every problem printed as file:line:col.
- id: fgs-verify-validate
  name: fgs-verify validate
  description: Check requirements/, verification/, models/ and trades/ (all problems at once, located)
  entry: fgs-verify validate
  language: python
  pass_filenames: false
  files: ^(requirements|verification|models|trades)/.*\.ya?ml$
