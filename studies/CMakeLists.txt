# sphield::studies — ballistic limit equations, ballistic-limit search, study files, the study
# driver with local worker processes or MPI ranks, the test-shot overlay, and sphield-study.
# See README.md here and docs/architecture.md.
find_package(Threads REQUIRED)
add_library(sphield_studies
  ble.cpp
  ballistic_search.cpp
  process.cpp
  case_runner.cpp
  executor.cpp
  mpi_executor.cpp
  study_keys.cpp
  study_file.cpp
  study_reference.cpp
  overlay.cpp
  study_driver.cpp
  validation.cpp
  validation_output.cpp
  validation_shots.cpp
)
add_library(sphield::studies ALIAS sphield_studies)
target_link_libraries(sphield_studies
  PUBLIC sphield::core nlohmann_json::nlohmann_json
  PRIVATE sphield::warnings MPI::MPI_CXX Threads::Threads)

add_executable(sphield-study sphield_study_main.cpp)
target_link_libraries(sphield-study PRIVATE sphield::studies sphield::warnings CLI11::CLI11)

# sphield-run: one case end to end (the case runner above, then sphield-report).
add_executable(sphield-run sphield_run_main.cpp)
target_link_libraries(sphield-run PRIVATE sphield::studies sphield::warnings CLI11::CLI11 fmt::fmt)

# sphield-validate: the verdicts against a test database (studies/validation.hpp).
add_executable(sphield-validate sphield_validate_main.cpp)
target_link_libraries(sphield-validate PRIVATE sphield::studies sphield::warnings CLI11::CLI11 fmt::fmt)
