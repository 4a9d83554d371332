#pragma once
// The gradient pass (pair_passes.hpp): kernel factors of every candidate pair, the velocity
// gradient (eq 21) with its correction, the temperature gradient and conduction; it keeps the
// pairs inside the support for the force pass. Included by the two builds' translation units
// only (passes_baseline.cpp, passes_avx2_fma.cpp: see there for the include order).
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "solver/pair/heat_conduction.hpp"
#include "solver/pair/kernel_factors.hpp"
#include "solver/pair/pair_loop.hpp"
#include "solver/pair/pair_passes.hpp"
#include "solver/pair/velocity_gradient.hpp"

namespace sphield::solver::pair {

// Where the gradient pass's pairs come from (pair_loop.hpp): the neighbour list, through the
// kernel factors; those inside the support are recorded for the force pass. (Isa: each build
// has its own.)
template <class Isa, int D>
struct GradientSource {
  using Record = KinematicRecord<D>;
  struct Scratch {
    std::vector<std::uint32_t> earlier;
    std::vector<double> f, h, fn;  // kernel_factor_batch's output
  };
  const Record* rec;
  const Kernel* kernel;
  double sigma, inv_q0;
  bool art_stress, wendland;
  const std::uint32_t *offsets, *upper, *indices;
  std::uint32_t *out_j, *lower_count, *count;
  double *out_f, *out_h, *out_fn;

  SPHIELD_PAIR_KERNEL void store(std::uint32_t slot, std::uint32_t partner,
                                 const PairGeometry<D>& g) const {
    out_j[slot] = partner;
    out_f[slot] = g.f;
    out_h[slot] = g.hij;
    if (art_stress) out_fn[slot] = g.fn;
  }
  template <class Emit>
  SPHIELD_PAIR_KERNEL void lower_pairs(std::uint32_t j, std::uint32_t lo, Scratch& s,
                                       Emit&& emit) const {
    std::uint32_t stored = offsets[j];
    if (lo > 0) {
      s.earlier.clear();
      for (std::uint32_t k = offsets[j]; k < upper[j]; ++k)
        if (indices[k] < lo) s.earlier.push_back(indices[k]);
      std::sort(s.earlier.begin(), s.earlier.end());
      for (const std::uint32_t i : s.earlier) {
        PairGeometry<D> g;
        if (!kernel_factors<D>(*kernel, inv_q0, art_stress, rec[i], rec[j], g)) continue;
        store(stored++, i, g);
        emit(i, g);
      }
    }
    lower_count[j] = stored - offsets[j];
  }
  template <class Emit>
  SPHIELD_PAIR_KERNEL void upper_pairs(std::uint32_t i, Scratch& s, Emit&& emit) const {
    const Record& me = rec[i];
    const std::uint32_t first = offsets[i] + lower_count[i];
    std::uint32_t active = first;
    const std::uint32_t m = offsets[i + 1] - upper[i];
    if (s.f.size() < m) {
      s.f.resize(m);
      s.h.resize(m);
      s.fn.resize(m);
    }
    const std::uint32_t* cand = indices + upper[i];
    if (wendland)
      kernel_factor_batch<D, true>(sigma, inv_q0, me, rec, cand, m, s.f.data(), s.h.data(),
                                   s.fn.data());
    else
      kernel_factor_batch<D, false>(sigma, inv_q0, me, rec, cand, m, s.f.data(), s.h.data(),
                                    s.fn.data());
    for (std::uint32_t t = 0; t < m; ++t) {
      if (s.f[t] == 0.0) continue;  // outside the support (or a zero kernel slope)
      const std::uint32_t j = cand[t];
      PairGeometry<D> g;
      g.r2 = 0;
      for (int d = 0; d < D; ++d) {
        g.dx[d] = me.x[d] - rec[j].x[d];
        g.r2 += g.dx[d] * g.dx[d];
      }
      g.hij = s.h[t];
      g.f = s.f[t];
      g.fn = s.fn[t];
      store(active++, j, g);
      emit(j, g);
    }
    count[i] = active - first;
  }
};

template <class Isa, int D, bool Axi, bool Thermal, bool Correct>
void gradient_pass(const PassInput& in, PairLists& lists, const GradientOutput& out) {
  const Fields& fields = in.fields;
  const std::size_t n = fields.n, n_total = fields.n_total;
  const NeighbourList& nbr = *in.neighbours.list;
  // A local copy: the compiler keeps its kind and constants in registers across the pair loop
  // (through a pointer it reloads them after every store to the pair arrays).
  const Kernel kernel = *in.settings.kernel;
  const double sigma = kernel.sigma();
  const bool art_stress = in.settings.artificial_stress;
  const double inv_q0 = in.settings.inv_q0;
  const auto n_all = static_cast<std::int64_t>(n_total);
  using Record = KinematicRecord<D>;
  using Sums = GradientSums<D>;
  auto& records = lists.kinematic_records<D>();
  records.resize(n_total);
  Record* rec = records.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t jj = 0; jj < n_all; ++jj) {
    const auto j = static_cast<std::size_t>(jj);
    for (int d = 0; d < D; ++d) {
      rec[j].x[d] = fields.x[d][j];
      rec[j].v[d] = fields.v[d][j];
    }
    rec[j].h = fields.h[j];
    rec[j].volume = fields.volume[j];
  }
  // Sized like the neighbour list, with a quarter spare when they grow: an impact's lists grow
  // for a while, and each reallocation copies and page-faults megabytes.
  auto size_like_list = [size = nbr.indices.size()](auto& v) {
    if (v.capacity() < size) v.reserve(size + size / 4);
    v.resize(size);
  };
  size_like_list(lists.j);
  size_like_list(lists.f);
  size_like_list(lists.h);
  if (art_stress) size_like_list(lists.fn);
  lists.count.resize(n);
  lists.lower.resize(n);
  auto& sums_store = lists.gradient_sums<D>();
  sums_store.resize(n);
  // One block of consecutive particles per thread (any partition gives the same sums).
  partition_blocks(n, static_cast<std::size_t>(std::max(1, omp_get_max_threads())),
                   nbr.offsets.data(), lists.blocks);

  const GradientSource<Isa, D> source{rec,
                                      &kernel,
                                      sigma,
                                      inv_q0,
                                      art_stress,
                                      kernel.kind() == core::KernelKind::wendland_c2,
                                      nbr.offsets.data(),
                                      in.neighbours.upper,
                                      nbr.indices.data(),
                                      lists.j.data(),
                                      lists.lower.data(),
                                      lists.count.data(),
                                      lists.f.data(),
                                      lists.h.data(),
                                      lists.fn.data()};

  const double* const temp = fields.temperature;
  const double* const kappa = fields.conductivity;
  const double* const mass = fields.mass;
  const double* const rho = fields.density;
  auto term = [=](std::size_t p, std::size_t q, const PairGeometry<D>& g, Sums& sp, Sums& sq)
                  SPHIELD_PAIR_LAMBDA {
                    velocity_gradient_pair<D, Correct>(rec[p], rec[q], g, sp, sq);
                    if constexpr (Thermal) {
                      const ThermalPoint tp{temp[p], kappa[p], rho[p], mass[p]};
                      const ThermalPoint tq{temp[q], kappa[q], rho[q], mass[q]};
                      heat_conduction_pair<D, Axi>(rec[p], rec[q], g, tp, tq, sp, sq);
                    }
                  };
  const double* const h0 = fields.h0;
  auto finish = [=](std::uint32_t i, const Sums& s) SPHIELD_PAIR_LAMBDA {
    Mat3 Li = velocity_gradient<D, Correct>(s, out.correction ? out.correction + i : nullptr);
    if constexpr (Axi) Li(2, 2) = hoop_velocity_gradient(rec[i].v[0], rec[i].x[0], h0[i]);
    out.velocity_gradient[i] = Li;
    if constexpr (Thermal) {
      double g2 = 0;
      for (int d = 0; d < D; ++d) g2 += s.temperature_gradient[d] * s.temperature_gradient[d];
      out.temperature_gradient_sq[i] = g2;
      out.conduction[i] = s.conduction;
    }
  };
  for_each_pair(lists.blocks, sums_store.data(), source, term, finish);
}

}  // namespace sphield::solver::pair
