# The user guide (docs/) against the code: the generated case, study and material references are
# up to date, and their keys are exactly those the readers accept; docs/equations.md names the
# places of the seed's equations (the "// eq (N)" markers).
sphield_add_tests(sphield-tests-docs
  TIERS unit
  SOURCES test_user_guide.cpp test_references.cpp test_equation_map.cpp
  LIBS sphield::core sphield::studies sphield::solver)
