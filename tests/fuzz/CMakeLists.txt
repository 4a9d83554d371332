# libFuzzer targets for the input readers (scripts/fuzz.sh builds and runs them; README.md).
# Built only with -DSPHIELD_FUZZ=ON and clang. The readers' sources are compiled here again with
# the fuzzer's coverage instrumentation and ASan/UBSan; only what the readers need (no CGAL,
# VTK or the solver core), to keep the clang build short.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHIELD_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()

set(sphield_fuzz_flags
  -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)

# The readers' sources: all of core/ (taken from its library, so a new core file is included),
# the study reader with what it calls, and the material models with their readers.
get_target_property(sphield_fuzz_core_sources sphield_core SOURCES)
list(TRANSFORM sphield_fuzz_core_sources PREPEND ${PROJECT_SOURCE_DIR}/core/)
file(GLOB sphield_fuzz_material_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/solver/materials/*.cpp)
add_library(sphield_fuzz_readers STATIC
  ${sphield_fuzz_core_sources}
  ${PROJECT_SOURCE_DIR}/studies/ble.cpp
  ${PROJECT_SOURCE_DIR}/studies/ballistic_search.cpp
  ${PROJECT_SOURCE_DIR}/studies/process.cpp
  ${PROJECT_SOURCE_DIR}/studies/case_runner.cpp
  ${PROJECT_SOURCE_DIR}/studies/study_keys.cpp
  ${PROJECT_SOURCE_DIR}/studies/study_file.cpp
  ${sphield_fuzz_material_sources}
)
target_include_directories(sphield_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}
                           ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(sphield_fuzz_readers PUBLIC SPHIELD_VERSION="${PROJECT_VERSION}")
add_dependencies(sphield_fuzz_readers sphield_revision)  # generated/sphield_revision.hpp
target_compile_options(sphield_fuzz_readers PRIVATE ${sphield_fuzz_flags} -fsanitize=fuzzer-no-link)
target_link_libraries(sphield_fuzz_readers
  PUBLIC tomlplusplus::tomlplusplus fmt::fmt hdf5::hdf5 Eigen3::Eigen nlohmann_json::nlohmann_json
         CLI11::CLI11)

# sphield_fuzz_target(NAME SOURCE): one libFuzzer binary in bin/.
function(sphield_fuzz_target NAME SOURCE)
  add_executable(${NAME} ${SOURCE})
  target_compile_options(${NAME} PRIVATE ${sphield_fuzz_flags} -fsanitize=fuzzer)
  target_link_options(${NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${NAME} PRIVATE SPHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${NAME} PRIVATE sphield_fuzz_readers hdf5::hdf5)
endfunction()

sphield_fuzz_target(fuzz-case-reader fuzz_case_reader.cpp)
sphield_fuzz_target(fuzz-study-reader fuzz_study_reader.cpp)
sphield_fuzz_target(fuzz-material-reader fuzz_material_reader.cpp)
sphield_fuzz_target(fuzz-particle-file fuzz_particle_file.cpp)
add_custom_target(sphield-fuzz
  DEPENDS fuzz-case-reader fuzz-study-reader fuzz-material-reader fuzz-particle-file)
