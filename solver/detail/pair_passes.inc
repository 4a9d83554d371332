// The two pair passes (included twice by solver/simulation.cpp: once for the baseline x86-64
// instruction set, once compiled for AVX2 + FMA and chosen at run time where the CPU has them).
// SPHIELD_PASS(name) names the variant being defined.

template <int D, bool Axi, bool Thermal, bool Correct>
void Simulation::SPHIELD_PASS(gradient_pass)() {
  // A local copy: the compiler keeps its kind and constants in registers across the pair loop
  // (through the member it reloads them after every store to the pair arrays).
  const Kernel kernel = *kernel_;
  const double sigma = kernel.sigma();
  const bool art_stress = case_.solver.artificial_stress;
  const double inv_q0 = 1.0 / q0_shape_;
  const auto n_all = static_cast<std::int64_t>(n_total_);
  using Record = detail::KinematicRecord<D>;
  using Sums = detail::GradientSums<D>;
  auto& records = kinematic_records<D>();
  records.resize(n_total_);
  Record* rec = records.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t jj = 0; jj < n_all; ++jj) {
    const auto j = static_cast<std::size_t>(jj);
    for (int d = 0; d < D; ++d) {
      rec[j].x[d] = x_[d][j];
      rec[j].v[d] = v_[d][j];
    }
    rec[j].h = h_[j];
    rec[j].volume = vol_[j];
  }
  // Sized like the neighbour list, with a quarter spare when they grow: an impact's lists grow
  // for a while, and each reallocation copies and page-faults megabytes.
  auto size_like_list = [n = nbr_.indices.size()](auto& v) {
    if (v.capacity() < n) v.reserve(n + n / 4);
    v.resize(n);
  };
  size_like_list(pair_j_);
  size_like_list(pair_f_);
  size_like_list(pair_h_);
  if (art_stress) size_like_list(pair_fn_);
  pair_count_.resize(n_);
  pair_lower_.resize(n_);
  auto& sums_store = gradient_sums<D>();
  sums_store.resize(n_);
  Sums* const sums = sums_store.data();
  // One block of consecutive particles per thread (any partition gives the same sums).
  const auto blocks = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  pass_blocks_.resize(blocks + 1);
  for (std::size_t b = 0; b <= blocks; ++b)
    pass_blocks_[b] = static_cast<std::uint32_t>(n_ * b / blocks);
  std::uint32_t* const out_j = pair_j_.data();
  double* const out_f = pair_f_.data();
  double* const out_h = pair_h_.data();
  double* const out_fn = pair_fn_.data();
  std::uint32_t* const lower_count = pair_lower_.data();
  const std::uint32_t* const offsets = nbr_.offsets.data();
  const std::uint32_t* const upper = nbr_upper_.data();
  const std::uint32_t* const indices = nbr_.indices.data();
  const double* const temp = temp_.data();
  const double* const kappa = kappa_.data();
  const double* const mass = m_.data();
  const double* const rho = rho_.data();

  // Kernel factors of the pair (p, q), dx = x_p - x_q: false outside the kernel support.
  struct Pair {
    double dx[D];
    double r2, hij, f, fn;
  };
  // The kernel factors of a run of candidates j (partners of `me`), branch-free so that the
  // loop vectorises (the AVX2 build evaluates four candidates per instruction): f and h_ij for
  // those inside the support, f = 0 marking the rest. The same operations as pair_kernel (the
  // kernel's branch-free shapes), so the factors are the same to the bit.
  auto kernel_batch_of = [=](auto wendland_tag, const Record& me, const std::uint32_t* cand,
                             std::uint32_t m, double* bf, double* bh, double* bfn) {
    constexpr bool wendland = decltype(wendland_tag)::value;
#pragma omp simd
    for (std::uint32_t t = 0; t < m; ++t) {
      const Record& b = rec[cand[t]];
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        const double dd = me.x[d] - b.x[d];
        r2 += dd * dd;
      }
      const double hij = 0.5 * (me.h + b.h);
      const bool inside = !(r2 >= 4.0 * hij * hij) & (r2 != 0.0);  // as pair_kernel (NaN stays in)
      const double r = std::sqrt(inside ? r2 : hij * hij);
      const double inv_hr = 1.0 / (hij * r);
      const double inv_h = r * inv_hr, q = r * inv_h;
      double hpow = inv_h;
      for (int d = 0; d < D; ++d) hpow *= inv_h;
      const double dshape =
          wendland ? Kernel::wendland_shape_derivative(q) : Kernel::cubic_shape_derivative(q);
      const double shape = wendland ? Kernel::wendland_shape(q) : Kernel::cubic_shape(q);
      const double w = shape * inv_q0, w2 = w * w;
      bf[t] = inside ? sigma * hpow * dshape * (hij * inv_hr) : 0.0;
      bh[t] = hij;
      bfn[t] = w2 * w2;  // artificial stress factor (unused without it)
    }
  };
  const bool wendland = kernel.kind() == core::KernelKind::wendland_c2;
  auto kernel_batch = [=](const Record& me, const std::uint32_t* cand, std::uint32_t m, double* bf,
                          double* bh, double* bfn) {
    if (wendland)
      kernel_batch_of(std::true_type{}, me, cand, m, bf, bh, bfn);
    else
      kernel_batch_of(std::false_type{}, me, cand, m, bf, bh, bfn);
  };
  auto pair_kernel = [=](const Record& a, const Record& b, Pair& g) {
    g.r2 = 0;
    for (int d = 0; d < D; ++d) {
      g.dx[d] = a.x[d] - b.x[d];
      g.r2 += g.dx[d] * g.dx[d];
    }
    g.hij = 0.5 * (a.h + b.h);
    if (g.r2 >= 4.0 * g.hij * g.hij || g.r2 == 0.0) return false;
    // 1/h and 1/r from one division.
    const double r = std::sqrt(g.r2);
    const double inv_hr = 1.0 / (g.hij * r);
    const double inv_h = r * inv_hr, q = r * inv_h;
    double hpow = inv_h;
    for (int d = 0; d < D; ++d) hpow *= inv_h;
    g.f = sigma * hpow * kernel.shape_derivative(q) * (g.hij * inv_hr);  // grad = f * dx
    g.fn = 0;
    if (art_stress) {
      const double w = kernel.shape(q) * inv_q0;
      const double w2 = w * w;
      g.fn = w2 * w2;
    }
    return true;
  };
  // Both halves of the pair (p, q), p < q: p's terms into sp, q's into sq.
  auto pair_sums = [=](std::size_t p, std::size_t q, const Pair& g, Sums& sp, Sums& sq) {
    const Record& a = rec[p];
    const Record& b = rec[q];
    const double vp = a.volume, vq = b.volume;
    for (int i = 0; i < D; ++i) {
      // (v_q - v_p) f dx is the same seen from q (both factors change sign): V_q of it to p, V_p to
      // q.
      const double dv = (b.v[i] - a.v[i]) * g.f;
      for (int k = 0; k < D; ++k) {
        const double u = dv * g.dx[k];
        sp.L[i][k] += vq * u;
        sq.L[i][k] += vp * u;
        if constexpr (Correct) {
          const double w = g.dx[i] * g.f * g.dx[k];
          sp.B[i][k] -= vq * w;
          sq.B[i][k] -= vp * w;
        }
      }
    }
    if constexpr (Thermal) {
      const double dt = (temp[q] - temp[p]) * g.f;
      for (int d = 0; d < D; ++d) {
        sp.temperature_gradient[d] += vq * dt * g.dx[d];
        sq.temperature_gradient[d] += vp * dt * g.dx[d];
      }
      const double kp = kappa[p], kq = kappa[q];
      if (kp > 0 && kq > 0) {
        // Cleary & Monaghan (1999) conductive term, pairwise antisymmetric (conserves energy):
        // m_q / (rho_p rho_q) kij (T_p - T_q) f r^2 / (r^2 + 0.01 h^2) for p, the mirror for q.
        const double kij = 4.0 * kp * kq / (kp + kq);
        double w = kij * (temp[p] - temp[q]) * g.f * g.r2 /
                   ((g.r2 + 0.01 * g.hij * g.hij) * rho[p] * rho[q]);
        if constexpr (Axi) {
          // Generalised form: M / (rho~_p rho~_q) * 2 pi r_bar (rho~ = 2 pi r rho).
          const double rp = std::abs(a.x[0]), rq = std::abs(b.x[0]);
          w *= 0.5 * (rp + rq) / (two_pi * rp * rq);
        }
        sp.conduction += mass[q] * w;
        sq.conduction -= mass[p] * w;
      }
    }
  };
  const auto nblocks = static_cast<std::int64_t>(blocks);
#pragma omp parallel for schedule(static)
  for (std::int64_t bb = 0; bb < nblocks; ++bb) {
    const std::uint32_t lo = pass_blocks_[static_cast<std::size_t>(bb)],
                        hi = pass_blocks_[static_cast<std::size_t>(bb) + 1];
    for (std::uint32_t i = lo; i < hi; ++i) sums[i] = Sums{};
    Sums sink{};  // the halves nobody in this block keeps
    // Pairs with a partner in an earlier block come first, in ascending partner index (the
    // order in which a single block would have added them).
    std::vector<std::uint32_t> earlier;
    std::vector<double> batch_f, batch_h, batch_fn;  // kernel_batch's output
    for (std::uint32_t j = lo; j < hi; ++j) {
      std::uint32_t stored = offsets[j];
      if (lo > 0) {
        earlier.clear();
        for (std::uint32_t k = offsets[j]; k < upper[j]; ++k)
          if (indices[k] < lo) earlier.push_back(indices[k]);
        std::sort(earlier.begin(), earlier.end());
        for (const std::uint32_t i : earlier) {
          Pair g;
          if (!pair_kernel(rec[i], rec[j], g)) continue;
          out_j[stored] = i;
          out_f[stored] = g.f;
          out_h[stored] = g.hij;
          if (art_stress) out_fn[stored] = g.fn;
          ++stored;
          pair_sums(i, j, g, sink, sums[j]);
        }
      }
      lower_count[j] = stored - offsets[j];
    }
    for (std::uint32_t i = lo; i < hi; ++i) {
      Sums self = sums[i];
      const Record& me = rec[i];
      const double* xi = me.x;
      const double* vi = me.v;
      // The pairs j > i inside the kernel support, with their kernel factors, are kept for the
      // force pass of this step (same positions, same h): it then skips the list's skin and the
      // kernel evaluation.
      const std::uint32_t first = offsets[i] + lower_count[i];
      std::uint32_t active = first;
      const std::uint32_t m = offsets[i + 1] - upper[i];
      if (batch_f.size() < m) {
        batch_f.resize(m);
        batch_h.resize(m);
        batch_fn.resize(m);
      }
      kernel_batch(me, indices + upper[i], m, batch_f.data(), batch_h.data(), batch_fn.data());
      for (std::uint32_t t = 0; t < m; ++t) {
        if (batch_f[t] == 0.0) continue;  // outside the support (or a zero kernel slope)
        const std::uint32_t j = indices[upper[i] + t];
        Pair g;
        g.r2 = 0;
        for (int d = 0; d < D; ++d) {
          g.dx[d] = me.x[d] - rec[j].x[d];
          g.r2 += g.dx[d] * g.dx[d];
        }
        g.hij = batch_h[t];
        g.f = batch_f[t];
        g.fn = batch_fn[t];
        out_j[active] = j;
        out_f[active] = g.f;
        out_h[active] = g.hij;
        if (art_stress) out_fn[active] = g.fn;
        ++active;
        pair_sums(i, j, g, self, j < hi ? sums[j] : sink);
      }
      pair_count_[i] = active - first;
      Mat3 Li = Mat3::Zero();
      if constexpr (Correct) {
        // Randles & Libersky (1996) normalisation: L = L_raw B^-1 is exact for linear velocity
        // fields on any particle arrangement (free surfaces, stretched lattices). Where B is
        // near-singular (isolated debris particles) the raw estimate is kept.
        Eigen::Matrix<double, D, D> Lr, Bm;
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) {
            Lr(a, b) = self.L[a][b];
            Bm(a, b) = self.B[a][b];
          }
        Mat3 C = Mat3::Identity();  // the corrected kernel gradient C grad (C = B^-T)
        if (Bm.determinant() > 0.2) {
          const Eigen::Matrix<double, D, D> Binv = Bm.inverse();
          Lr = (Lr * Binv).eval();
          for (int a = 0; a < D; ++a)
            for (int b = 0; b < D; ++b) C(a, b) = Binv(b, a);
        }
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) Li(a, b) = Lr(a, b);
        if (!corr_.empty()) corr_[i] = C;
      } else {
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) Li(a, b) = self.L[a][b];
      }
      if constexpr (Axi) Li(2, 2) = vi[0] / std::max(xi[0], 0.25 * h0_[i]);
      L_[i] = Li;
      if constexpr (Thermal) {
        double g2 = 0;
        for (int d = 0; d < D; ++d)
          g2 += self.temperature_gradient[d] * self.temperature_gradient[d];
        grad_t2_[i] = g2;
        cond_[i] = self.conduction;
      }
    }
  }
}

template <int D, bool Axi, bool Correct>
void Simulation::SPHIELD_PASS(force_pass)() {
  const double alpha = case_.solver.artificial_viscosity_alpha;
  const double beta = case_.solver.artificial_viscosity_beta;
  const bool art_stress = case_.solver.artificial_stress;
  const auto n_all = static_cast<std::int64_t>(n_total_);
  // Tensor component (a, b) in the record's symmetric layout.
  constexpr auto sym = detail::sym_index<D>;
  using Record = detail::ForceRecord<D>;
  using Sums = detail::ForceSums<D>;
  auto& records = force_records<D>();
  records.resize(n_total_);
  Record* rec = records.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t jj = 0; jj < n_all; ++jj) {
    const auto j = static_cast<std::size_t>(jj);
    auto& r = rec[j];
    for (int d = 0; d < D; ++d) {
      r.x[d] = x_[d][j];
      r.v[d] = v_[d][j];
    }
    r.mass = m_[j];
    r.density = rho_[j];
    r.sound_speed = cs_[j];
    bool has_r = false;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b) {
        const int c = a == b ? a : (D == 2 ? xy : a + b + 2);  // the global xx yy zz xy xz yz
        r.P[sym(a, b)] = P_[c][j];
        r.R[sym(a, b)] = R_[c][j];
        has_r = has_r || R_[c][j] != 0.0;
      }
    r.has_artificial_stress = has_r ? 1 : 0;
    // What j contributes to a contact pair: its compressive pressure only, ring-scaled.
    const double pc = -std::max(p_[j], 0.0);
    double axi_scale = 1.0;
    if constexpr (Axi)
      axi_scale = 1.0 / (two_pi * std::max(std::abs(x_[0][j]), 0.25 * h_[j] / 1.3));
    r.contact_pressure = pc * axi_scale / (rho_[j] * rho_[j]);
    // Its own term of a contact pair (real particles: ring radius from r and h0).
    double axi_self = 1.0;
    if constexpr (Axi) axi_self = j < n_ ? 1.0 / (two_pi * std::max(x_[0][j], 0.25 * h0_[j])) : 0.0;
    r.contact_pressure_self = pc * axi_self / (rho_[j] * rho_[j]);
    r.body = body_[j];
  }
  auto& sums_store = force_sums<D>();
  sums_store.resize(n_);
  Sums* const sums = sums_store.data();
  const std::uint32_t* const offsets = nbr_.offsets.data();
  const std::uint32_t* const lower_count = pair_lower_.data();
  const std::uint32_t* const count = pair_count_.data();
  const std::uint32_t* const pj = pair_j_.data();
  const double* const pf = pair_f_.data();
  const double* const ph = pair_h_.data();
  const double* const pfn = pair_fn_.data();
  const double* const volp = vol_.data();

  // Both halves of the pair (p, q), p < q (grad = f (x_p - x_q)): p's terms into sp, q's into sq.
  auto pair_force = [=, this](std::size_t p, std::size_t q, double f, double hij, double fn,
                              Sums& sp, Sums& sq) {
    const Record& a = rec[p];
    const Record& b = rec[q];
    double dx[D], dv[D], grad[D];
    double r2 = 0, vdotx = 0;
    for (int d = 0; d < D; ++d) {
      dx[d] = a.x[d] - b.x[d];
      dv[d] = a.v[d] - b.v[d];
      r2 += dx[d] * dx[d];
      vdotx += dv[d] * dx[d];
    }
    for (int d = 0; d < D; ++d) grad[d] = f * dx[d];
    const double mp = a.mass, mq = b.mass;

    // Monaghan (1992) artificial viscosity, approaching pairs only.
    double visc = 0;
    if (vdotx < 0) {
      // mu = h v.x / (r^2 + 0.01 h^2), visc = (-alpha c mu + beta mu^2) / rho_bar, with the two
      // divisions folded into one reciprocal.
      const double cij = 0.5 * (a.sound_speed + b.sound_speed);
      const double den = r2 + 0.01 * hij * hij, rho_sum = a.density + b.density;
      const double inv = 1.0 / (den * rho_sum);
      const double mu = hij * vdotx * rho_sum * inv;
      visc = (-alpha * cij * mu + beta * mu * mu) * 2.0 * den * inv;
      if constexpr (Axi) visc /= two_pi * 0.5 * (std::abs(a.x[0]) + std::abs(b.x[0]));
      const double vsig = a.sound_speed + b.sound_speed - 3.0 * vdotx / std::sqrt(r2);
      sp.vsig = std::max(sp.vsig, vsig);
      sq.vsig = std::max(sq.vsig, vsig);
    }
    const double visc_work = 0.5 * visc * vdotx * f;  // per unit mass of the partner
    if (a.body != b.body) {
      // Contact between bodies: compressive pressure only; each side does the work of its own.
      const double sp_c = a.contact_pressure_self + b.contact_pressure;
      const double sq_c = b.contact_pressure_self + a.contact_pressure;
      double dvg = 0;
      for (int d = 0; d < D; ++d) {
        sp.acc[d] += mq * (-visc * grad[d] + sp_c * grad[d]);
        sq.acc[d] += mp * (visc * grad[d] - sq_c * grad[d]);
        dvg += dv[d] * grad[d];
      }
      sp.de += mq * (visc_work - a.contact_pressure_self * dvg);
      sq.de += mp * (visc_work - b.contact_pressure_self * dvg);
      return;
    }
    // Artificial stress only where one of the two carries it (most of an elastic plate: none).
    const bool with_r = (a.has_artificial_stress | b.has_artificial_stress) != 0;
    double r_work = 0;  // fn (R_p + R_q) : v_pq (x) grad
    if constexpr (Correct) {
      // Virtual-power partner of the corrected velocity gradient
      // L_i = sum_j V_j v_ji (x) C_i grad_ij: F_i = sum_j V_i V_j (sigma_i C_i + sigma_j C_j)
      // grad_ij (antisymmetric in the pair, so momentum is conserved), and de_i = sigma_i : L_i /
      // rho_i over the same pairs is its exact energy partner. Per unit mass of i, with V sigma = m
      // P rho~: m_j (P_i C_i rho~_i / rho~_j + P_j C_j rho~_j / rho~_i) grad. The particle's own
      // stress then acts only through the strain it was computed from; the plain (P_i + P_j) form
      // adds P_i sum_j m_j grad, which at a free surface is O(h / H) of a bent plate's stiffness.
      // Artificial stress and viscosity keep the plain form.
      const Mat3& Cp = corr_[p];
      const Mat3& Cq = corr_[q];
      const double ratio = (mp * volp[q]) / (volp[p] * mq);  // rho~_p / rho~_q
      double gp[D], gq[D];
      for (int i = 0; i < D; ++i) {
        gp[i] = 0;
        gq[i] = 0;
        for (int k = 0; k < D; ++k) {
          gp[i] += Cp(i, k) * grad[k];
          gq[i] += Cq(i, k) * grad[k];
        }
      }
      // p: weights m_q rho~_p / rho~_q on P_p C_p, m_q rho~_q / rho~_p on P_q C_q; q: the mirror.
      const double wpp = mq * ratio, wpq = mq / ratio, wqq = mp / ratio, wqp = mp * ratio;
      double pp_work = 0, pq_work = 0;  // P_p : v_pq (x) C_p grad, P_q : v_pq (x) C_q grad
      for (int i = 0; i < D; ++i) {
        double s = 0, t = 0;
        for (int k = 0; k < D; ++k) {
          const int c = sym(i, k);
          s += a.P[c] * gp[k];
          t += b.P[c] * gq[k];
          pp_work += a.P[c] * dv[i] * gp[k];
          pq_work += b.P[c] * dv[i] * gq[k];
        }
        double r_force = 0;
        if (with_r)
          for (int k = 0; k < D; ++k) {
            const double rs = fn * (a.R[sym(i, k)] + b.R[sym(i, k)]);
            r_force += rs * grad[k];
            r_work += rs * dv[i] * grad[k];
          }
        sp.acc[i] += wpp * s + wpq * t + mq * (r_force - visc * grad[i]);
        sq.acc[i] -= wqq * t + wqp * s + mp * (r_force - visc * grad[i]);
      }
      // de: sigma_p : L_p / rho_p over the pair (the mirror for q), viscosity and R work.
      sp.de += mq * (visc_work - 0.5 * r_work) - wpp * pp_work;
      sq.de += mp * (visc_work - 0.5 * r_work) - wqq * pq_work;
    } else {
      double s[D];
      double pp_work = 0, pq_work = 0;  // P_p : v_pq (x) grad, P_q : v_pq (x) grad
      for (int i = 0; i < D; ++i) {
        double t = -visc * grad[i];
        for (int k = 0; k < D; ++k) {
          const int c = sym(i, k);
          double S = a.P[c] + b.P[c];
          if (with_r) {
            const double rs = fn * (a.R[c] + b.R[c]);
            S += rs;
            r_work += rs * dv[i] * grad[k];
          }
          t += S * grad[k];
          const double vg = dv[i] * grad[k];
          pp_work += a.P[c] * vg;
          pq_work += b.P[c] * vg;
        }
        s[i] = t;
      }
      for (int i = 0; i < D; ++i) {
        sp.acc[i] += mq * s[i];
        sq.acc[i] -= mp * s[i];
      }
      // Energy: exact partner of the momentum equation, -P_p : m_q v_pq (x) grad (q: mirror).
      sp.de += mq * (visc_work - 0.5 * r_work - pp_work);
      sq.de += mp * (visc_work - 0.5 * r_work - pq_work);
    }
  };
  const auto nblocks = static_cast<std::int64_t>(pass_blocks_.size() - 1);
#pragma omp parallel for schedule(static)
  for (std::int64_t bb = 0; bb < nblocks; ++bb) {
    const std::uint32_t lo = pass_blocks_[static_cast<std::size_t>(bb)],
                        hi = pass_blocks_[static_cast<std::size_t>(bb) + 1];
    for (std::uint32_t i = lo; i < hi; ++i) sums[i] = Sums{};
    Sums sink{};
    // The gradient pass's block-boundary pairs first (partner in an earlier block, ascending).
    for (std::uint32_t j = lo; j < hi; ++j) {
      for (std::uint32_t k = offsets[j]; k < offsets[j] + lower_count[j]; ++k)
        pair_force(pj[k], j, pf[k], ph[k], art_stress ? pfn[k] : 0.0, sink, sums[j]);
    }
    for (std::uint32_t i = lo; i < hi; ++i) {
      Sums self = sums[i];
      const std::uint32_t first = offsets[i] + lower_count[i];
      const std::uint32_t last = first + count[i];
      for (std::uint32_t k = first; k < last; ++k) {
        const std::uint32_t j = pj[k];
        pair_force(i, j, pf[k], ph[k], art_stress ? pfn[k] : 0.0, self, j < hi ? sums[j] : sink);
      }
      const Record& me = rec[i];
      double de = self.de;
      if constexpr (Axi) {
        // Hoop terms: a_r += -sigma_tt / (rho r), de/dt += sigma_tt v_r / (rho r).
        const double stt = -state_[i].pressure + state_[i].deviatoric_stress(2, 2);
        const double r_eff = std::max(me.x[0], 0.25 * h0_[i]);
        self.acc[0] += -stt / (me.density * r_eff);
        de += stt * me.v[0] / (me.density * r_eff);
      }
      for (int d = 0; d < D; ++d) a_[d][i] = self.acc[d];
      if (D == 2) a_[2][i] = 0.0;
      de_[i] = de + (thermal_ ? cond_[i] : 0.0);
      vsig_[i] = std::max(2.0 * me.sound_speed, self.vsig);
    }
  }
}
