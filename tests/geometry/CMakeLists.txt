sphield_add_tests(sphield-tests-geometry
  TIERS unit
  SOURCES test_layout.cpp test_particle_file.cpp
  LIBS sphield::geometry)
add_dependencies(sphield-tests-geometry sphield-layout)
