# sphield-calibrate-spall: fits the metal_damage spall constants (see
# studies/calibration/README.md). Added from the top level with add_subdirectory(tools/calibrate-spall).
# The 1-D flyer-plate model is a library of its own: the tests check the shipped calibration with it.
add_library(sphield_flyer_plate STATIC flyer_plate.cpp)
target_include_directories(sphield_flyer_plate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(sphield_flyer_plate PUBLIC sphield::solver PRIVATE sphield::warnings)
target_compile_options(sphield_flyer_plate PRIVATE $<$<CONFIG:Release>:-O3>)

add_executable(sphield-calibrate-spall main.cpp)
target_link_libraries(sphield-calibrate-spall PRIVATE sphield_flyer_plate sphield::warnings CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_options(sphield-calibrate-spall PRIVATE $<$<CONFIG:Release>:-O3>)
