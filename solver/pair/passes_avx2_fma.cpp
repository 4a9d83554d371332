// The AVX2 + FMA build of the pair passes (isa.hpp), for x86-64 CPUs with both (every server
// since 2013), chosen at run time so that the default build stays portable.
//
// Everything the passes include is included first, compiled for the baseline instruction set:
// the per-pair kernels (always inlined, so compiled into the passes with AVX2 + FMA), Eigen,
// the standard library. Only the passes themselves (the pass templates, their pair sources and
// the pair loop) are compiled under `#pragma GCC target("avx2,fma")`: an out-of-line copy of
// any shared inline function (std::sort, a vector's growth) stays a baseline one, whichever
// translation unit the linker takes it from.
#include <omp.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "solver/kernels.hpp"
#include "solver/pair/artificial_stress.hpp"
#include "solver/pair/artificial_viscosity.hpp"
#include "solver/pair/axisymmetric.hpp"
#include "solver/pair/contact.hpp"
#include "solver/pair/heat_conduction.hpp"
#include "solver/pair/isa.hpp"
#include "solver/pair/kernel_factors.hpp"
#include "solver/pair/momentum_energy.hpp"
#include "solver/pair/pair_passes.hpp"
#include "solver/pair/records.hpp"
#include "solver/pair/velocity_gradient.hpp"

#if SPHIELD_PAIR_AVX2_FMA
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "solver/pair/pass_table.hpp"  // the pair loop and the passes (force_pass.hpp, ...)
#pragma GCC pop_options

namespace sphield::solver::pair {

const PassTable& avx2_fma_pass_table() {
  static const PassTable table = make_pass_table<Avx2Fma>();
  return table;
}

}  // namespace sphield::solver::pair
#else
#include "solver/pair/pass_table.hpp"

namespace sphield::solver::pair {

// No second build (another compiler or CPU, or a build already for AVX2): the baseline passes.
const PassTable& avx2_fma_pass_table() { return baseline_pass_table(); }

}  // namespace sphield::solver::pair
#endif
