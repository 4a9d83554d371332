# SPH core: kernels, neighbours, EOS, strength, verification problems.
sphield_add_tests(sphield-tests-solver
  TIERS unit verification
  SOURCES
    test_kernels.cpp
    test_pair_kernels.cpp
    test_neighbours.cpp
    test_eos.cpp
    test_elastic_plastic.cpp
    test_verification.cpp
    test_run_output.cpp
    test_particle_fields.cpp
    test_heat_conduction.cpp
    test_thread_governor.cpp
    test_verdict_monitor.cpp
    test_resting_bodies.cpp
  LIBS sphield::solver sphield::geometry)

# Material models of the seed (metals eqs 1-8, composites eqs 9-16).
sphield_add_tests(sphield-tests-materials
  TIERS unit verification
  SOURCES
    test_metal_damage.cpp
    test_metal_failure.cpp
    test_composite_damage.cpp
  LIBS sphield::solver)
