#pragma once
// The force pass (pair_passes.hpp): accelerations and energy rates over the pairs the
// gradient pass of the same step found (eq 22 with artificial viscosity and stress; contact
// between bodies; the axisymmetric hoop terms). Included by the two builds' translation units
// only (passes_baseline.cpp, passes_avx2_fma.cpp: see there for the include order).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/pair/artificial_viscosity.hpp"
#include "solver/pair/axisymmetric.hpp"
#include "solver/pair/contact.hpp"
#include "solver/pair/momentum_energy.hpp"
#include "solver/pair/pair_loop.hpp"
#include "solver/pair/pair_passes.hpp"

namespace sphield::solver::pair {

/// A pair the gradient pass kept: grad-W factor, h_ij, artificial-stress factor.
struct StoredPair {
  double f, hij, fn;
};

/// Where the force pass's pairs come from (pair_loop.hpp): the gradient pass's lists.
template <class Isa>
struct ForcePairSource {
  struct Scratch {};
  const std::uint32_t *offsets, *lower_count, *count, *pj;
  const double *pf, *ph, *pfn;
  bool art_stress;

  template <class Emit>
  SPHIELD_PAIR_KERNEL void lower_pairs(std::uint32_t j, std::uint32_t, Scratch&,
                                       Emit&& emit) const {
    for (std::uint32_t k = offsets[j]; k < offsets[j] + lower_count[j]; ++k)
      emit(pj[k], StoredPair{pf[k], ph[k], art_stress ? pfn[k] : 0.0});
  }
  template <class Emit>
  SPHIELD_PAIR_KERNEL void upper_pairs(std::uint32_t i, Scratch&, Emit&& emit) const {
    const std::uint32_t first = offsets[i] + lower_count[i];
    const std::uint32_t last = first + count[i];
    for (std::uint32_t k = first; k < last; ++k)
      emit(pj[k], StoredPair{pf[k], ph[k], art_stress ? pfn[k] : 0.0});
  }
};

template <class Isa, int D, bool Axi, bool Correct>
void force_pass(const PassInput& in, PairLists& lists, const ForceOutput& out) {
  const Fields& fields = in.fields;
  const std::size_t n = fields.n;
  const double alpha = in.settings.alpha;
  const double beta = in.settings.beta;
  const bool art_stress = in.settings.artificial_stress;
  const auto n_all = static_cast<std::int64_t>(fields.n_total);
  constexpr auto sym = sym_index<D>;
  using Record = ForceRecord<D>;
  using Sums = ForceSums<D>;
  auto& records = lists.force_records<D>();
  records.resize(fields.n_total);
  Record* rec = records.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t jj = 0; jj < n_all; ++jj) {
    const auto j = static_cast<std::size_t>(jj);
    auto& r = rec[j];
    for (int d = 0; d < D; ++d) {
      r.x[d] = fields.x[d][j];
      r.v[d] = fields.v[d][j];
    }
    r.mass = fields.mass[j];
    r.density = fields.density[j];
    r.sound_speed = fields.sound_speed[j];
    bool has_r = false;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b) {
        const int c = a == b ? a : (D == 2 ? 3 : a + b + 2);  // the global xx yy zz xy xz yz
        r.P[sym(a, b)] = fields.P[c][j];
        r.R[sym(a, b)] = fields.R[c][j];
        has_r = has_r || fields.R[c][j] != 0.0;
      }
    r.has_artificial_stress = has_r ? 1 : 0;
    // Its contact pressure term, with the ring radius its own terms use (mirror ghosts: their
    // source's), so that a contact pair's forces cancel.
    double ring_scale = 1.0;
    if constexpr (Axi)
      ring_scale = 1.0 / (two_pi * ring_radius(std::abs(fields.x[0][j]), fields.h0[j]));
    r.contact_pressure = contact_pressure(fields.pressure[j], fields.density[j], ring_scale);
    r.body = fields.body[j];
  }
  auto& sums_store = lists.force_sums<D>();
  sums_store.resize(n);
  const ForcePairSource<Isa> source{in.neighbours.list->offsets.data(),
                                    lists.lower.data(),
                                    lists.count.data(),
                                    lists.j.data(),
                                    lists.f.data(),
                                    lists.h.data(),
                                    lists.fn.data(),
                                    art_stress};

  const Mat3* const corr = fields.correction;
  const double* const volp = fields.volume;
  // Both halves of the pair (p, q), p < q (grad = f (x_p - x_q)): p's terms into sp, q's into sq.
  auto term = [=](std::size_t p, std::size_t q, const StoredPair& pair, Sums& sp,
                  Sums& sq) SPHIELD_PAIR_LAMBDA {
    const Record& a = rec[p];
    const Record& b = rec[q];
    const PairKinematics<D> k = pair_kinematics(a, b, pair.f);
    const double visc =
        artificial_viscosity<D, Axi>(alpha, beta, a, b, pair.hij, k.r2, k.vdotx, sp.vsig, sq.vsig);
    const double visc_work = 0.5 * visc * k.vdotx * pair.f;  // per unit mass of the partner
    // The viscosity's heating, a part of de/dt of every kind of pair (below), kept apart for the
    // material's temperature (StepInput::shock_heating).
    sp.visc_heat += b.mass * visc_work;
    sq.visc_heat += a.mass * visc_work;
    // An image across the axis (real particles stay at r > 0): p's own term with its signed
    // ring mass (momentum_energy.hpp).
    const double own_sign = Axi && b.x[0] < 0.0 ? -1.0 : 1.0;
    if (a.body != b.body) {
      contact_pair(a, b, k, visc, visc_work, sp, sq, own_sign);
    } else if constexpr (Correct) {
      corrected_momentum_energy_pair(a, b, k, pair.fn, visc, visc_work, corr[p], corr[q], volp[p],
                                     volp[q], sp, sq);
    } else {
      momentum_energy_pair(a, b, k, pair.fn, visc, visc_work, sp, sq, own_sign);
    }
  };
  const MaterialPoint* const state = fields.state;
  const double* const h0 = fields.h0;
  const bool thermal = in.settings.thermal;
  auto finish = [=](std::uint32_t i, const Sums& s) SPHIELD_PAIR_LAMBDA {
    const Record& me = rec[i];
    double acc[D];
    for (int d = 0; d < D; ++d) acc[d] = s.acc[d];
    double de = s.de;
    if constexpr (Axi) {
      const double stt = -state[i].pressure + state[i].deviatoric_stress(2, 2);
      hoop_terms(stt, me.density, me.x[0], h0[i], me.v[0], acc[0], de);
    }
    for (int d = 0; d < D; ++d) out.acceleration[d][i] = acc[d];
    if (D == 2) out.acceleration[2][i] = 0.0;
    out.energy_rate[i] = de + (thermal ? out.conduction[i] : 0.0);
    out.signal_speed[i] = std::max(2.0 * me.sound_speed, s.vsig);
    out.viscous_heating[i] = s.visc_heat;
  };
  for_each_pair(lists.blocks, sums_store.data(), source, term, finish);
}

}  // namespace sphield::solver::pair
