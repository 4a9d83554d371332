# Test tiers: Catch2 tags [unit], [verification], [validation] become ctest labels.
# One executable per component; one ctest entry per (executable, tier).
include(CTest)
add_library(sphield_catch_main OBJECT catch_main.cpp)
target_link_libraries(sphield_catch_main PUBLIC Catch2::Catch2)

# sphield_add_tests(NAME TIERS unit verification SOURCES a.cpp b.cpp LIBS sphield::solver)
function(sphield_add_tests NAME)
  cmake_parse_arguments(ARG "" "" "TIERS;SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES} $<TARGET_OBJECTS:sphield_catch_main>)
  target_link_libraries(${NAME} PRIVATE Catch2::Catch2 sphield::warnings ${ARG_LIBS})
  target_compile_definitions(${NAME} PRIVATE
    SPHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPHIELD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  foreach(tier IN LISTS ARG_TIERS)
    add_test(NAME ${NAME}.${tier} COMMAND ${NAME} "[${tier}]" --reporter compact)
    set_tests_properties(${NAME}.${tier} PROPERTIES LABELS ${tier}
      ENVIRONMENT "SPHIELD_MATERIALS=${PROJECT_SOURCE_DIR}/materials;SPHIELD_BIN=${PROJECT_BINARY_DIR}/bin;OMP_NUM_THREADS=2")
  endforeach()
endfunction()

foreach(component core geometry solver postproc studies reports)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt AND NOT component IN_LIST SPHIELD_SKIP)
    add_subdirectory(${component})
  endif()
endforeach()
# The shipped spall calibration against the measurements, with the calibration tool's 1-D model.
if(TARGET sphield_flyer_plate)
  add_subdirectory(tools)
endif()
# The user guide's references against the case and study readers (docs/).
if(NOT "geometry" IN_LIST SPHIELD_SKIP AND NOT "studies" IN_LIST SPHIELD_SKIP)
  add_subdirectory(docs)
endif()
# The installed toolchain on its own: cmake --install, then runs from the installed files (tests/install/).
if(TARGET sphield-run AND TARGET sphield-report AND TARGET sphield-study)
  add_subdirectory(install)
endif()
