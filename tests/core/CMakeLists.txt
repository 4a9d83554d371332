# core/ on its own (links no CGAL and no VTK): units, the case reader, input errors, fingerprints.
sphield_add_tests(sphield-tests-core
  TIERS unit
  SOURCES test_units.cpp test_case_reader.cpp test_input_error.cpp test_layout_fingerprint.cpp
          test_parameters.cpp test_cli_main.cpp
  LIBS sphield::core)
