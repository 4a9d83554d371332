# sphield::core — what every binary uses: units, the TOML reader and its limits, InputError, the
# case schema and reader, the particle-file schema (HDF5), atomic file writes, build info. No
# CGAL, no VTK (those are geometry/'s and reports/').
add_library(sphield_core
  build_info.cpp
  install_paths.cpp
  input_error.cpp
  units.cpp
  particle_set.cpp
  toml_reader.cpp
  lattice.cpp
  parameters.cpp
  key_reference.cpp
  case_keys.cpp
  case_reader.cpp
  case_reference.cpp
  cli_main.cpp
  atomic_file.cpp
  particle_file.cpp
  particle_file_write.cpp
  layout_fingerprint.cpp
  material_density.cpp
)
add_library(sphield::core ALIAS sphield_core)
target_include_directories(sphield_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(sphield_core PUBLIC SPHIELD_VERSION="${PROJECT_VERSION}")
# The git revision: generated/sphield_revision.hpp, rewritten at every build (CMakeLists.txt).
add_dependencies(sphield_core sphield_revision)
# No source-tree path is compiled in: the binaries find <exe dir>/../share/sphield/materials,
# installed or in the build tree (core/install_paths.hpp, cmake/SphieldInstall.cmake).
target_link_libraries(sphield_core
  PUBLIC tomlplusplus::tomlplusplus fmt::fmt CLI11::CLI11
  PRIVATE sphield::warnings hdf5::hdf5)
