#include "calibration.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sphield::tools {

using solver::CompositeDamageModel;
using solver::CompositeDamageParams;
using solver::Mat3;
using solver::Mat6;
using solver::MaterialPoint;
using solver::StepInput;
using solver::Vec6;

namespace {

constexpr double kHuge = 1e30;

Mat3 strain_rate_tensor(const Vec6& v) {
  Mat3 e;
  e << v(0), 0.5 * v(3), 0.5 * v(4), 0.5 * v(3), v(1), 0.5 * v(5), 0.5 * v(4), 0.5 * v(5), v(2);
  return e;
}

Vec6 stress_voigt(const MaterialPoint& mp) {
  return solver::to_voigt_stress(mp.deviatoric_stress - mp.pressure * Mat3::Identity());
}

struct Trial {
  MaterialPoint mp;
  Vec6 stress;
};

Trial trial_step(const CompositeDamageModel& m, const MaterialPoint& start, const Vec6& deps,
                 double dt, double e1) {
  Trial t{start, Vec6::Zero()};
  StepInput in;
  in.dt = dt;
  in.velocity_gradient = strain_rate_tensor(deps / dt);
  in.density = start.density * std::exp(-deps.head<3>().sum());
  in.specific_internal_energy = e1;
  m.update(in, t.mp);
  t.stress = stress_voigt(t.mp);
  return t;
}

bool is_tension_component(const Mode& m) { return m.component >= 3 || m.sign > 0; }

}  // namespace

UniaxialResult run_uniaxial(const CompositeDamageModel& model, const UniaxialTest& test) {
  const int k = test.component;
  const double dt = test.strain_step / test.strain_rate;
  MaterialPoint mp;
  mp.density = model.reference_density();
  Vec6 lateral = Vec6::Zero();  // lateral strain increments, warm start from the last step
  UniaxialResult r;
  double strain = 0, time = 0;
  bool past_peak = false;
  double last_eq14 = 0;
  const Mat6& C0 = model.local_stiffness();
  while (strain < test.max_strain) {
    Vec6 deps = lateral;
    deps(k) = test.sign * test.strain_step;
    const Vec6 s0 = stress_voigt(mp);
    const double e1 = mp.specific_internal_energy + s0.dot(deps) / mp.density;
    const Vec6 keep = (Vec6::Ones() - solver::damage_vector(mp));
    const Mat6 J = keep.asDiagonal() * C0;
    Trial t = trial_step(model, mp, deps, dt, e1);
    for (int it = 0; it < 20; ++it) {
      Vec6 res = t.stress;
      res(k) = 0;
      if (t.mp.failed ||
          res.norm() <= 1e-10 * (std::abs(t.stress(k)) + C0(k, k) * test.strain_step))
        break;
      Eigen::Matrix<double, 5, 5> Jf;
      Eigen::Matrix<double, 5, 1> rf;
      int ii = 0;
      for (int i = 0; i < 6; ++i) {
        if (i == k) continue;
        int jj = 0;
        for (int j = 0; j < 6; ++j) {
          if (j == k) continue;
          Jf(ii, jj++) = J(i, j);
        }
        rf(ii++) = res(i);
      }
      const Eigen::Matrix<double, 5, 1> d = Jf.fullPivLu().solve(-rf);
      ii = 0;
      for (int i = 0; i < 6; ++i) {
        if (i == k) continue;
        deps(i) += d(ii++);
      }
      t = trial_step(model, mp, deps, dt, e1);
    }
    lateral = deps;
    lateral(k) = 0;
    if (t.mp.failed) {
      r.failure_time = time + dt;
      r.eq14_at_failure = last_eq14;
      break;
    }
    mp = t.mp;
    strain += test.strain_step;
    time += dt;
    const double value = test.sign * t.stress(k);
    const double w = solver::damage_vector(mp)(k);
    {
      // Local = laminate axes at zero angle: the stress components are already local.
      const Vec6 omega = solver::damage_vector(mp);
      const double p_eos =
          model.params().eos.evaluate(mp.density, mp.specific_internal_energy).pressure;
      const Vec6 eff = model.effective_stress(t.stress, omega, p_eos);
      const double kept = k < 3 ? omega(k) * std::max(p_eos, 0.0) : 0.0;
      last_eq14 = std::abs(t.stress(k) - ((1.0 - omega(k)) * eff(k) - kept));
    }
    r.strain.push_back(strain);
    r.stress.push_back(value);
    r.damage.push_back(w);
    // The first peak: once the stress has dropped below 95 % of it, it is frozen (under
    // compression the kept EOS pressure makes the stress rise again at large strain).
    if (!past_peak && value > r.peak_stress) {
      r.peak_stress = value;
      r.strain_at_peak = strain;
      r.damage_at_peak = w;
      r.time_at_peak = time;
    } else if (value < 0.95 * r.peak_stress) {
      past_peak = true;
    }
    if (past_peak && test.stop_at_peak) break;
    if (past_peak && r.residual_time < 0 && value <= test.residual * r.peak_stress) {
      r.residual_time = time;
      r.dissipation_at_residual = mp.specific_dissipation;
      if (!(model.params().critical_dissipation < kHuge)) break;
    }
  }
  return r;
}

std::vector<Mode> laminate_modes(const CompositeDamageParams& p) {
  const Mat6 S = p.stiffness.inverse();
  const auto& s = p.strengths;
  const double e1 = p.ply.young_1;
  std::vector<Mode> modes;
  auto modulus = [&](int k) { return 1.0 / S(k, k); };
  const bool ud = p.stacking == solver::Stacking::unidirectional;
  for (int a = 0; a < 2; ++a) {
    const double e = modulus(a);
    const std::string axis = std::to_string(a + 1);
    if (ud) {
      const double xt = a == 0 ? s.tensile_1 : s.tensile_2,
                   xc = a == 0 ? s.compressive_1 : s.compressive_2;
      modes.push_back({axis + "t", a, 1, e, xt, a == 0 ? "Xt" : "Yt"});
      modes.push_back({axis + "c", a, -1, e, xc, a == 0 ? "Xc" : "Yc"});
    } else {
      // Fibre failure of the plies along the load: laminate strain = ply fibre strain X/E1.
      modes.push_back(
          {axis + "t", a, 1, e, s.tensile_1 * e / e1, "Xt E_L/E1 (fibre-failure strain)"});
      modes.push_back(
          {axis + "c", a, -1, e, s.compressive_1 * e / e1, "Xc E_L/E1 (fibre-failure strain)"});
    }
  }
  modes.push_back({"3t", 2, 1, modulus(2), s.tensile_3, "Zt"});
  modes.push_back({"3c", 2, -1, modulus(2), s.compressive_3, "Zc"});
  if (p.stacking == solver::Stacking::quasi_isotropic) {
    const double g = modulus(3);
    modes.push_back({"12", 3, 1, g, g * 2.0 * std::min(s.tensile_1, s.compressive_1) / e1,
                     "G_L 2 min(Xt, Xc)/E1 (fibre failure in the +-45 plies)"});
  } else {
    modes.push_back({"12", 3, 1, modulus(3), s.shear_12, "S12"});
  }
  modes.push_back({"13", 4, 1, modulus(4), s.shear_13, "S13"});
  modes.push_back({"23", 5, 1, modulus(5), s.shear_23, "S23"});
  return modes;
}

namespace {

struct ModeParams {
  double threshold, rate, onsager;
};

void set_mode(CompositeDamageParams& p, const Mode& m, const ModeParams& mp) {
  auto& k = p.kinetics[static_cast<std::size_t>(m.component)];
  if (m.component >= 3) {
    k.tensile_threshold = k.compressive_threshold = mp.threshold;
    k.tensile_rate = k.compressive_rate = mp.rate;
  } else if (m.sign > 0) {
    k.tensile_threshold = mp.threshold;
    k.tensile_rate = mp.rate;
  } else {
    k.compressive_threshold = mp.threshold;
    k.compressive_rate = mp.rate;
  }
  p.onsager(m.component, m.component) = mp.onsager;
}

CompositeDamageParams isolated(const CompositeDamageParams& base) {
  CompositeDamageParams p = base;
  p.dimension = 3;
  p.layup_angle = 0;
  p.onsager.setZero();
  for (auto& k : p.kinetics) {
    k.tensile_threshold = k.compressive_threshold = kHuge;
    k.tensile_rate = k.compressive_rate = 0;
  }
  return p;
}

UniaxialTest reference_test(const Mode& m, const CalibrationOptions& opt, bool stop_at_peak) {
  UniaxialTest t;
  t.component = m.component;
  t.sign = m.sign;
  t.strain_rate = opt.strain_rate;
  t.strain_step = m.target / m.modulus / opt.steps_to_strength;
  t.max_strain = 60.0 * m.target / m.modulus;
  t.stop_at_peak = stop_at_peak;
  t.residual = opt.residual;
  return t;
}

UniaxialResult run_mode(const CompositeDamageParams& base, const Mode& m, const ModeParams& mp,
                        double dstar, const CalibrationOptions& opt, bool stop_at_peak) {
  CompositeDamageParams p = base;
  set_mode(p, m, mp);
  p.critical_dissipation = dstar;
  return run_uniaxial(CompositeDamageModel(p), reference_test(m, opt, stop_at_peak));
}

/// Fits threshold and rate (targets 1, 2) and, for a mode that owns its Onsager entry, A_kk
/// (target 3), with D*^C given.
ModeParams fit_mode(const CompositeDamageParams& base, const Mode& m, ModeParams mp,
                    bool owns_onsager, double dstar, const CalibrationOptions& opt) {
  for (int outer = 0; outer < 12; ++outer) {
    // (2): omega at the peak falls monotonically with B (lambda = B sigma_t^2 / (E eps_dot)).
    double lo = std::log(mp.rate) - std::log(30.0), hi = std::log(mp.rate) + std::log(30.0);
    auto damage_at_peak = [&](double log_b) {
      ModeParams q = mp;
      q.rate = std::exp(log_b);
      q.onsager = mp.onsager * mp.rate / q.rate;  // keep the eq (14) term (~ A B) while B moves
      return run_mode(base, m, q, kHuge, opt, true).damage_at_peak;
    };
    while (damage_at_peak(lo) < opt.peak_damage) lo -= std::log(30.0);
    while (damage_at_peak(hi) > opt.peak_damage) hi += std::log(30.0);
    for (int it = 0; it < 40 && hi - lo > 1e-7; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (damage_at_peak(mid) > opt.peak_damage)
        lo = mid;
      else
        hi = mid;
    }
    const double rate = std::exp(0.5 * (lo + hi));
    mp.onsager *= mp.rate / rate;
    mp.rate = rate;
    // (1): scale the threshold at fixed lambda.
    const auto r = run_mode(base, m, mp, kHuge, opt, true);
    const double scale = m.target / r.peak_stress;
    mp.threshold *= scale;
    mp.rate /= scale * scale;
    mp.onsager *= scale * scale;
    // (3): D^C at the residual point is proportional to A_kk.
    double change = 0;
    if (owns_onsager && mp.onsager > 0) {
      const double a_probe = mp.onsager;
      ModeParams q = mp;
      q.onsager = a_probe;
      const auto full = run_mode(base, m, q, kHuge, opt, false);
      if (full.residual_time < 0)
        throw std::runtime_error(
            fmt::format("calibration: mode {} never softens to the residual (threshold {:.4g} Pa, "
                        "B {:.4g}, A {:.4g}, peak {:.4g} at strain {:.4g}, last stress {:.4g} at "
                        "strain {:.4g}, damage {:.4g})",
                        m.name, q.threshold, q.rate, q.onsager, full.peak_stress,
                        full.strain_at_peak, full.stress.empty() ? 0.0 : full.stress.back(),
                        full.strain.empty() ? 0.0 : full.strain.back(),
                        full.damage.empty() ? 0.0 : full.damage.back()));
      const double a_new = a_probe * dstar / full.dissipation_at_residual;
      change = std::abs(a_new / mp.onsager - 1);
      mp.onsager = a_new;
    }
    if (std::abs(scale - 1) < 1e-5 && change < 1e-4) break;
  }
  return mp;
}

}  // namespace

Calibration calibrate(const CompositeDamageParams& base, const CalibrationOptions& opt) {
  const auto modes = laminate_modes(base);
  std::vector<ModeParams> mp(modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const double lambda = 1.0 / (2.0 * opt.peak_damage);
    const double s = 0.9 * modes[i].target;
    mp[i] = {s, lambda * modes[i].modulus * opt.strain_rate / (s * s), 0.0};
  }
  CompositeDamageParams work = isolated(base);
  // Phase 1: thresholds and rates without the eq (14) term (A = 0).
  for (std::size_t i = 0; i < modes.size(); ++i) {
    mp[i] = fit_mode(work, modes[i], mp[i], false, kHuge, opt);
    set_mode(work, modes[i], mp[i]);
  }
  // Phase 2: D^C at the residual point per unit A_kk (D^C = A_kk int omega_dot^2/rho dt), with a
  // probe so small that its eq (14) term is negligible.
  std::vector<double> per_unit_a(modes.size(), 0.0);
  double dstar = kHuge;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    if (!is_tension_component(modes[i])) continue;
    const double a_small = 1e-6 * modes[i].target /
                           (base.stiffness(modes[i].component, modes[i].component) * mp[i].rate);
    ModeParams q = mp[i];
    q.onsager = a_small;
    const auto r = run_mode(work, modes[i], q, kHuge, opt, false);
    if (r.residual_time < 0)
      throw std::runtime_error(fmt::format(
          "calibration: mode {} never softens to the residual (threshold {:.4g} Pa, B {:.4g}, peak "
          "{:.4g} at strain {:.4g}, last stress {:.4g} at strain {:.4g}, damage {:.4g})",
          modes[i].name, q.threshold, q.rate, r.peak_stress, r.strain_at_peak,
          r.stress.empty() ? 0.0 : r.stress.back(), r.strain.empty() ? 0.0 : r.strain.back(),
          r.damage.empty() ? 0.0 : r.damage.back()));
    per_unit_a[i] = r.dissipation_at_residual / a_small;
    dstar = std::min(dstar, 1e-6 * r.dissipation_at_residual);  // a trial scale with tiny A's
  }
  auto set_onsager = [&](double d) {
    for (std::size_t i = 0; i < modes.size(); ++i) {
      if (is_tension_component(modes[i])) mp[i].onsager = d / per_unit_a[i];
    }
    for (std::size_t i = 0; i < modes.size(); ++i) {
      if (!is_tension_component(modes[i])) {
        for (std::size_t j = 0; j < modes.size(); ++j) {
          if (is_tension_component(modes[j]) && modes[j].component == modes[i].component)
            mp[i].onsager = mp[j].onsager;
        }
      }
      set_mode(work, modes[i], mp[i]);
    }
  };
  // Phase 3: the eq (14) term is proportional to A (failure is at a fixed omega history): scale
  // D*^C to the limit, then refit every mode with the term present and rescale until stable.
  for (int round = 0; round < 8; ++round) {
    set_onsager(dstar);
    double worst = 0;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const auto r = run_mode(work, modes[i], mp[i], dstar, opt, false);
      worst = std::max(worst, r.eq14_at_failure / modes[i].target);
    }
    if (!(worst > 0)) break;
    const double f = opt.eq14_limit / worst;
    dstar *= f;
    set_onsager(dstar);
    if (round > 0 && std::abs(f - 1) < 0.01) break;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      if (!is_tension_component(modes[i])) continue;
      mp[i] = fit_mode(work, modes[i], mp[i], true, dstar, opt);
      per_unit_a[i] = dstar / mp[i].onsager;
      set_mode(work, modes[i], mp[i]);
    }
    set_onsager(dstar);
    for (std::size_t i = 0; i < modes.size(); ++i) {
      if (is_tension_component(modes[i])) continue;
      mp[i] = fit_mode(work, modes[i], mp[i], false, dstar, opt);
      set_mode(work, modes[i], mp[i]);
    }
  }
  Calibration c;
  c.critical_dissipation = dstar;
  CompositeDamageParams full = work;
  full.critical_dissipation = dstar;
  const CompositeDamageModel model(full);
  for (std::size_t i = 0; i < modes.size(); ++i) {
    ModeResult mr;
    mr.mode = modes[i];
    mr.threshold = mp[i].threshold;
    mr.rate = mp[i].rate;
    mr.onsager = mp[i].onsager;
    mr.at_reference = run_uniaxial(model, reference_test(modes[i], opt, false));
    for (const double rate : {1e-3, 1.0, 1e2, opt.strain_rate, 1e4, 1e5}) {
      CalibrationOptions o = opt;
      o.strain_rate = rate;
      mr.rate_sensitivity.emplace_back(
          rate, run_uniaxial(model, reference_test(modes[i], o, true)).peak_stress);
    }
    c.modes.push_back(std::move(mr));
  }
  return c;
}

CompositeDamageParams apply(const CompositeDamageParams& base, const Calibration& c) {
  CompositeDamageParams p = base;
  p.onsager.setZero();
  for (const auto& m : c.modes) set_mode(p, m.mode, {m.threshold, m.rate, m.onsager});
  p.critical_dissipation = c.critical_dissipation;
  return p;
}

}  // namespace sphield::tools
