# sphield::solver — SPH core, material models, time integration, run I/O.
add_library(sphield_solver
  materials/elastic_plastic.cpp
  materials/metal_damage.cpp
  materials/voigt.cpp
  materials/laminate.cpp
  materials/composite_kinetics.cpp
  materials/composite_damage.cpp
  materials/composite_damage_reader.cpp
  materials/metal_damage_reader.cpp
  materials/material_keys.cpp
  materials/material_reference.cpp
  materials/material_library.cpp
  neighbours.cpp
  pair/passes_baseline.cpp
  pair/passes_avx2_fma.cpp
  detail/checkpoint_io.cpp
  detail/positive_part.cpp
  ghosts.cpp
  particle_fields.cpp
  simulation.cpp
  simulation_boundaries.cpp
  simulation_diagnostics.cpp
  simulation_resting.cpp
  simulation_materials.cpp
  run_output.cpp
  verdict_monitor.cpp
)
add_library(sphield::solver ALIAS sphield_solver)
target_link_libraries(sphield_solver
  PUBLIC sphield::geometry Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE sphield::warnings hdf5::hdf5 fmt::fmt)
target_compile_options(sphield_solver PRIVATE $<$<CONFIG:Release>:-O3>)
# Neither errno from math functions nor floating-point exception flags are used anywhere; without
# them sqrt and guarded (selected) arithmetic can be vectorised (the pair passes' kernel batches).
# Neither option changes a computed value.
target_compile_options(sphield_solver PRIVATE -fno-math-errno -fno-trapping-math)
# The pair passes add each pair's halves from two code paths (inside a block, across a block
# boundary: see solver/pair/pair_loop.hpp); they must round alike for the thread-count
# independence. With fused multiply-adds (the AVX2 + FMA build), the basic-block (SLP)
# vectoriser packed the same source differently in the two paths and the fusions differed
# (1 and 2 threads then disagreed in the last bits); without it they agree (bench cases a, b, c
# and the [threads] tests, GCC 12). Loop vectorisation (the kernel batches) stays on.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(pair/passes_baseline.cpp pair/passes_avx2_fma.cpp simulation.cpp
    PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()

add_executable(sphield-solve sphield_solve_main.cpp)
target_link_libraries(sphield-solve PRIVATE sphield::solver sphield::warnings CLI11::CLI11 fmt::fmt)
# The verdict monitor judges with the post-processor's analysis (absent where postproc is skipped).
target_link_libraries(sphield-solve PRIVATE $<TARGET_NAME_IF_EXISTS:sphield_postproc>)
target_compile_definitions(sphield-solve PRIVATE
  $<$<TARGET_EXISTS:sphield_postproc>:SPHIELD_SOLVE_HAS_POSTPROC>)
