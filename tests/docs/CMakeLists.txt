# The user guide (docs/) against the code: the generated case reference is up to date, and the
# keys of the case and study references are exactly those the readers accept.
sphield_add_tests(sphield-tests-docs
  TIERS unit
  SOURCES test_user_guide.cpp
  LIBS sphield::core sphield::studies)
