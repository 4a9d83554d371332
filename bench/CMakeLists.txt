# Benchmarks (bench/README.md): measured here, never asserted in tests.
add_executable(sphield-bench sphield_bench.cpp)
target_link_libraries(sphield-bench PRIVATE sphield::solver sphield::geometry sphield::warnings CLI11::CLI11)
# The soak (bench/README.md): mutated case files through sphield-layout and sphield-solve.
add_executable(sphield-soak sphield_soak.cpp)
target_link_libraries(sphield-soak PRIVATE sphield::warnings CLI11::CLI11 fmt::fmt)
