#pragma once
// The table of one build's pair passes: one function per (layout, thermal, correction)
// combination, so that the dispatch (pair_passes.cpp) is a lookup. Included by the builds'
// translation units only.
#include "solver/pair/force_pass.hpp"
#include "solver/pair/gradient_pass.hpp"
#include "solver/pair/pair_passes.hpp"

namespace sphield::solver::pair {

using GradientPassFn = void (*)(const PassInput&, PairLists&, const GradientOutput&);
using ForcePassFn = void (*)(const PassInput&, PairLists&, const ForceOutput&);

/// Layouts: 0 planar, 1 axisymmetric, 2 three-dimensional (pass_layout()).
struct PassTable {
  GradientPassFn gradient[3][2][2];  // [layout][thermal][gradient_correction]
  ForcePassFn force[3][2];           // [layout][force_correction]
};

template <class Isa, int D, bool Axi>
void fill_pass_table(PassTable& t, int layout) {
  t.gradient[layout][0][0] = &gradient_pass<Isa, D, Axi, false, false>;
  t.gradient[layout][0][1] = &gradient_pass<Isa, D, Axi, false, true>;
  t.gradient[layout][1][0] = &gradient_pass<Isa, D, Axi, true, false>;
  t.gradient[layout][1][1] = &gradient_pass<Isa, D, Axi, true, true>;
  t.force[layout][0] = &force_pass<Isa, D, Axi, false>;
  t.force[layout][1] = &force_pass<Isa, D, Axi, true>;
}

template <class Isa>
PassTable make_pass_table() {
  PassTable t{};
  fill_pass_table<Isa, 2, false>(t, 0);
  fill_pass_table<Isa, 2, true>(t, 1);
  fill_pass_table<Isa, 3, false>(t, 2);
  return t;
}

/// The two builds' tables (passes_baseline.cpp, passes_avx2_fma.cpp; without a second build,
/// avx2_fma_pass_table() is the baseline one).
const PassTable& baseline_pass_table();
const PassTable& avx2_fma_pass_table();

}  // namespace sphield::solver::pair
