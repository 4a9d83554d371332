cmake_minimum_required(VERSION 3.25)
project(sphield VERSION 0.1.0 DESCRIPTION "SPH toolchain for spacecraft debris shields" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHIELD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPHIELD_WERROR "Treat warnings as errors" OFF)
option(SPHIELD_NATIVE "Optimise for the build machine (-march=native)" OFF)
option(SPHIELD_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SPHIELD_BUILD_BENCH "Build the benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SphieldWarnings)
include(SphieldSanitizers)

# Dependencies (Debian 12 packages, installed by scripts/setup.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C CXX)   # Debian's VTK links VTK::mpi: MPI must come first
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML
             RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle
             RenderingAnnotation IOImage FiltersCore FiltersGeneral)
find_package(CGAL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(SPHIELD_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()

# Version and git revision, for --version and the provenance in summary.json, post.json,
# study.json and the reports (core/build_info.hpp). The revision is the source tree's at build
# time (cmake/SphieldRevision.cmake writes generated/sphield_revision.hpp at every build, and
# once here); "unknown" when the sources are not a git checkout of their own (a tarball, also
# one unpacked inside some other repository) or git is missing.
find_package(Git QUIET)
set(SPHIELD_REVISION_HEADER ${PROJECT_BINARY_DIR}/generated/sphield_revision.hpp)
set(SPHIELD_REVISION_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
    -DOUTPUT=${SPHIELD_REVISION_HEADER} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/SphieldRevision.cmake)
execute_process(COMMAND ${SPHIELD_REVISION_COMMAND})
add_custom_target(sphield_revision ALL COMMAND ${SPHIELD_REVISION_COMMAND}
                  BYPRODUCTS ${SPHIELD_REVISION_HEADER}
                  COMMENT "git revision -> generated/sphield_revision.hpp" VERBATIM)
file(STRINGS ${SPHIELD_REVISION_HEADER} sphield_revision_line REGEX "define SPHIELD_GIT_REVISION")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" SPHIELD_GIT_REVISION "${sphield_revision_line}")
set(SPHIELD_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Developer convenience: components to leave out of this build tree (e.g. "reports;studies").
set(SPHIELD_SKIP "" CACHE STRING "Components not to build (development only)")
foreach(component core geometry solver postproc studies reports)
  if(NOT component IN_LIST SPHIELD_SKIP)
    add_subdirectory(${component})
  endif()
endforeach()
# Calibration tools for the material library (materials/README.md); the user guide generator (docs/).
foreach(tool calibrate-composite calibrate-spall gen-docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/${tool}/CMakeLists.txt AND NOT "tools" IN_LIST SPHIELD_SKIP)
    add_subdirectory(tools/${tool})
  endif()
endforeach()
if(SPHIELD_BUILD_BENCH)
  add_subdirectory(bench)
  # The benchmark runs from the build tree only (never installed): its default materials folder
  # is the source tree's.
  target_compile_definitions(sphield-bench PRIVATE SPHIELD_SOURCE_MATERIALS="${PROJECT_SOURCE_DIR}/materials")
endif()
if(SPHIELD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# libFuzzer targets for the input readers (clang only; scripts/fuzz.sh builds and runs them).
option(SPHIELD_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(SPHIELD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install rules, man pages and the Debian package (cmake --install, cpack -G DEB).
include(SphieldInstall)

message(STATUS "sphield ${PROJECT_VERSION} (${SPHIELD_GIT_REVISION}) build type ${CMAKE_BUILD_TYPE}")
message(STATUS "  Eigen ${Eigen3_VERSION}, HDF5 ${HDF5_VERSION}, VTK ${VTK_VERSION}, CGAL ${CGAL_VERSION}")
message(STATUS "  OpenMP ${OpenMP_CXX_VERSION}, MPI ${MPI_CXX_VERSION}, sanitizers ${SPHIELD_SANITIZE}")
