// The baseline x86-64 build of the pair passes (isa.hpp), and the dispatch between the builds.
#include <cstdlib>
#include <string_view>

#include "solver/pair/pass_table.hpp"

namespace sphield::solver::pair {

const PassTable& baseline_pass_table() {
  static const PassTable table = make_pass_table<Baseline>();
  return table;
}

bool avx2_fma_available() {
#if SPHIELD_PAIR_AVX2_FMA
  static const bool available = [] {
    const char* isa = std::getenv("SPHIELD_ISA");
    if (isa && std::string_view(isa) == "baseline") return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return available;
#else
  return false;
#endif
}

namespace {

const PassTable& table_for(const Settings& s) {
  return s.avx2_fma && avx2_fma_available() ? avx2_fma_pass_table() : baseline_pass_table();
}

int pass_layout(const Settings& s) { return s.dimension == 3 ? 2 : s.axisymmetric ? 1 : 0; }

}  // namespace

void run_gradient_pass(const PassInput& in, PairLists& lists, const GradientOutput& out) {
  const Settings& s = in.settings;
  table_for(s).gradient[pass_layout(s)][s.thermal][s.gradient_correction](in, lists, out);
}

void run_force_pass(const PassInput& in, PairLists& lists, const ForceOutput& out) {
  const Settings& s = in.settings;
  table_for(s).force[pass_layout(s)][in.fields.correction != nullptr](in, lists, out);
}

}  // namespace sphield::solver::pair
