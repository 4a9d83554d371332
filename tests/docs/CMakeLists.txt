# The user guide (docs/) against the code: the generated case, study and material references are
# up to date, and their keys are exactly those the readers accept.
sphield_add_tests(sphield-tests-docs
  TIERS unit
  SOURCES test_user_guide.cpp test_references.cpp
  LIBS sphield::core sphield::studies sphield::solver)
