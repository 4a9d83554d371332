// sphield-calibrate-spall: fits the metal_damage constants sigma*, B, eta0 (and then D* and
// Lambda1) of a material file to measured flyer-plate spall strengths, with the 1-D flyer-plate
// model of flyer_plate.hpp (the procedure is in studies/calibration/README.md).
//
//   sphield-calibrate-spall --material Al6061-T6 --velocity 196,288,490
//       --spall 0.81,0.96,1.08 --pressure 1.4,2.2,3.8 --fit -o cal.json
//
// Without --fit it only evaluates the material file as it is.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "core/units.hpp"
#include "solver/materials/material_library.hpp"
#include "tools/calibrate-spall/flyer_plate.hpp"

namespace {

using sphield::calibration::FlyerPlateResult;
using sphield::calibration::FlyerPlateSetup;
using sphield::calibration::simulate_flyer_plate;
using sphield::solver::MetalDamageParams;

struct Test {
  double velocity = 0;  // m/s
  double spall = 0;     // Pa (0 = no measurement)
  double pressure = 0;  // Pa (0 = no measurement)
};

std::vector<FlyerPlateResult> run_all(const FlyerPlateSetup& base, const MetalDamageParams& p,
                                      const std::vector<Test>& tests) {
  std::vector<FlyerPlateResult> out(tests.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < tests.size(); ++i) {
    FlyerPlateSetup s = base;
    s.material = p;
    s.impact_velocity = tests[i].velocity;
    out[i] = simulate_flyer_plate(s);
  }
  return out;
}

// Sum of squared relative spall-strength errors; a run without a pull-back counts as 100 %.
double misfit(const std::vector<FlyerPlateResult>& r, const std::vector<Test>& tests) {
  double f = 0;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    if (tests[i].spall <= 0) continue;
    const double rel = r[i].spall_strength > 0 ? r[i].spall_strength / tests[i].spall - 1.0 : 1.0;
    f += rel * rel;
  }
  return f;
}

// Nelder-Mead on x = log(parameters) (standard coefficients 1, 2, 0.5, 0.5).
template <class F>
std::vector<double> nelder_mead(F&& f, std::vector<double> x0, double step, int max_evaluations,
                                int& used) {
  const std::size_t n = x0.size();
  std::vector<std::vector<double>> s(n + 1, x0);
  std::vector<double> fs(n + 1);
  for (std::size_t i = 0; i < n; ++i) s[i + 1][i] += step;
  for (std::size_t i = 0; i <= n; ++i) fs[i] = f(s[i]);
  used = static_cast<int>(n + 1);
  const auto combine = [&](const std::vector<double>& a, const std::vector<double>& b, double t) {
    std::vector<double> r(n);
    for (std::size_t k = 0; k < n; ++k) r[k] = a[k] + t * (b[k] - a[k]);
    return r;
  };
  while (used < max_evaluations) {
    std::vector<std::size_t> order(n + 1);
    for (std::size_t i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return fs[a] < fs[b]; });
    auto s2 = s;
    auto f2 = fs;
    for (std::size_t i = 0; i <= n; ++i) s[i] = s2[order[i]], fs[i] = f2[order[i]];
    if (fs[n] - fs[0] < 1e-6 * (1e-12 + std::abs(fs[0])) || fs[0] < 1e-6) break;
    std::vector<double> centroid(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) centroid[k] += s[i][k] / static_cast<double>(n);
    const auto xr = combine(centroid, s[n], -1.0);
    const double fr = f(xr);
    ++used;
    if (fr < fs[0]) {
      const auto xe = combine(centroid, s[n], -2.0);
      const double fe = f(xe);
      ++used;
      if (fe < fr)
        s[n] = xe, fs[n] = fe;
      else
        s[n] = xr, fs[n] = fr;
    } else if (fr < fs[n - 1]) {
      s[n] = xr, fs[n] = fr;
    } else {
      const auto xc = combine(centroid, s[n], 0.5);
      const double fc = f(xc);
      ++used;
      if (fc < fs[n]) {
        s[n] = xc, fs[n] = fc;
      } else {
        for (std::size_t i = 1; i <= n; ++i) {
          s[i] = combine(s[0], s[i], 0.5);
          fs[i] = f(s[i]);
          ++used;
        }
      }
    }
  }
  return s[static_cast<std::size_t>(std::min_element(fs.begin(), fs.end()) - fs.begin())];
}

// A comma-separated list of numbers given to `option`; anything else is a one-line error naming it.
std::vector<double> split_numbers(const std::string& option, const std::string& text,
                                  double scale) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const auto item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) {
      double value = 0;
      const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
      if (ec != std::errc() || end != item.data() + item.size() || !std::isfinite(value)) {
        throw sphield::core::InputError(option + " = '" + text + "': '" + item +
                                        "' is not a number");
      }
      out.push_back(value * scale);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void print_table(const std::vector<Test>& tests, const std::vector<FlyerPlateResult>& r,
                 std::ostream& os) {
  os << "| impact (m/s) | spall sim (GPa) | spall meas. (GPa) | error | peak -sigma_xx sim (GPa) | "
        "peak p sim (GPa) | peak meas. (GPa) | error (sigma_xx) | strain rate (1/s) | omega max | "
        "failed cells |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const auto& t = tests[i];
    const auto pct = [](double sim, double meas) {
      return meas > 0 && sim > 0 ? fmt::format("{:+.1f} %", 100.0 * (sim / meas - 1.0))
                                 : std::string("-");
    };
    os << fmt::format(
        "| {:.0f} | {:.3f} | {} | {} | {:.3f} | {:.3f} | {} | {} | {:.2g} | {:.3f} | {} |\n",
        t.velocity, r[i].spall_strength / 1e9,
        t.spall > 0 ? fmt::format("{:.2f}", t.spall / 1e9) : "-", pct(r[i].spall_strength, t.spall),
        r[i].peak_stress / 1e9, r[i].peak_pressure / 1e9,
        t.pressure > 0 ? fmt::format("{:.2f}", t.pressure / 1e9) : "-",
        pct(r[i].peak_stress, t.pressure), r[i].strain_rate, r[i].max_volume_damage,
        r[i].failed_cells);
  }
}

// Free-surface velocity of an SPH run (sphield-solve RUN/snapshots/*.h5): the mean axial
// velocity of the rear-wall particles within 1.5 spacings of its rear face and 2 mm of the axis.
FlyerPlateResult analyse_run(const std::filesystem::path& run, double rho0, double c0) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(run / "snapshots"))
    if (entry.path().extension() == ".h5") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.size() < 10)
    throw sphield::core::InputError(run.string() + ": fewer than 10 snapshots");
  const auto first = sphield::core::read_particle_file(files.front());
  const auto target = static_cast<std::int32_t>(first.body_names.size()) - 1;  // the rear wall
  double rear = -1e300;
  for (std::size_t i = 0; i < first.size(); ++i)
    if (first.body[i] == target) rear = std::max(rear, first.position[i][1]);
  std::vector<std::size_t> ids;
  for (std::size_t i = 0; i < first.size(); ++i)
    if (first.body[i] == target && first.position[i][1] > rear - 1.5 * first.spacing_m &&
        std::abs(first.position[i][0]) < 2e-3)
      ids.push_back(i);
  // Gauge: the target's particles within 0.3 mm of its mid-plane and 2 mm of the axis (mean p
  // and mean -sigma_yy over them, as a manganin gauge averages over its grid).
  double front = 1e300;
  for (std::size_t i = 0; i < first.size(); ++i)
    if (first.body[i] == target) front = std::min(front, first.position[i][1]);
  const double mid = 0.5 * (front + rear);
  std::vector<std::size_t> gauge;
  for (std::size_t i = 0; i < first.size(); ++i)
    if (first.body[i] == target && std::abs(first.position[i][1] - mid) < 3e-4 &&
        std::abs(first.position[i][0]) < 2e-3)
      gauge.push_back(i);
  FlyerPlateResult r;
  for (const auto& f : files) {
    const auto s = sphield::core::read_particle_file(f);
    double v = 0;
    for (auto i : ids) v += s.velocity[i][1];
    r.time.push_back(s.time_s);
    r.free_surface_velocity.push_back(v / static_cast<double>(ids.size()));
    const auto dev = s.tensors.find("deviatoric_stress");
    double p = 0, syy = 0;
    for (auto i : gauge) {
      p += s.pressure[i];
      if (dev != s.tensors.end()) syy += dev->second[i][1];  // (xx, yy, zz, xy, xz, yz)
    }
    p /= static_cast<double>(gauge.size());
    syy /= static_cast<double>(gauge.size());
    r.peak_pressure = std::max(r.peak_pressure, p);
    r.peak_stress = std::max(r.peak_stress, p - syy);
    if (auto it = s.scalars.find("volume_damage"); it != s.scalars.end())
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s.body[i] == target) r.max_volume_damage = std::max(r.max_volume_damage, it->second[i]);
    if (auto it = s.scalars.find("failed"); it != s.scalars.end()) {
      int failed = 0;
      for (std::size_t i = 0; i < s.size(); ++i)
        failed += (s.body[i] == target && it->second[i] > 0.5) ? 1 : 0;
      r.failed_cells = failed;
    }
  }
  sphield::calibration::analyse_pullback(r.time, r.free_surface_velocity, rho0, c0, r);
  return r;
}

struct SpallCommand {
  std::string material, materials_dir = "materials", velocities, spalls, pressures, output;
  std::string flyer = "2 mm", target = "4 mm", cell = "10 um";
  bool fit = false, derive = false;
  double threshold_min = 0;
  int max_evaluations = 120;
  std::vector<std::string> runs;
};

void add_options(CLI::App& app, SpallCommand& o) {
  app.add_option("--material", o.material, "material name (materials/NAME.toml)")->required();
  app.add_option("--materials-dir", o.materials_dir, "material library folder");
  app.add_option("--velocity", o.velocities, "impact velocities, m/s, comma separated")->required();
  app.add_option("--spall", o.spalls, "measured spall strengths, GPa, comma separated (0 = none)");
  app.add_option("--pressure", o.pressures,
                 "measured peak stresses, GPa, comma separated (0 = none)");
  app.add_option("--flyer", o.flyer, "flyer thickness (symmetric impact, same material)");
  app.add_option("--target", o.target, "target thickness");
  app.add_option("--cell", o.cell, "cell size");
  app.add_flag("--fit", o.fit, "fit sigma*, B, eta0 (then D* and Lambda1) to the spall strengths");
  app.add_flag("--derive", o.derive, "set Lambda1 and D* from the runs (implied by --fit)");
  app.add_option("--threshold-min", o.threshold_min, "lower bound of sigma* in the fit (GPa)");
  app.add_option("--max-evaluations", o.max_evaluations,
                 "Nelder-Mead budget (each = one run per velocity)");
  app.add_option("-o,--output", o.output,
                 "JSON file with the setup, the results and the constants");
  app.add_option("--from-runs", o.runs,
                 "analyse sphield-solve run folders (one per velocity) instead of the 1-D model")
      ->delimiter(',');
}

std::vector<Test> read_tests(const SpallCommand& o) {
  std::vector<Test> tests;
  for (double v : split_numbers("--velocity", o.velocities, 1.0)) tests.push_back({v, 0, 0});
  const auto sp = split_numbers("--spall", o.spalls, 1e9);
  const auto pr = split_numbers("--pressure", o.pressures, 1e9);
  if (sp.size() > tests.size() || pr.size() > tests.size()) {
    throw sphield::core::InputError("--spall / --pressure: more values than --velocity has (" +
                                    std::to_string(tests.size()) + ")");
  }
  for (std::size_t i = 0; i < tests.size(); ++i) {
    if (i < sp.size()) tests[i].spall = sp[i];
    if (i < pr.size()) tests[i].pressure = pr[i];
  }
  return tests;
}

// --from-runs: the gauges of SPH runs instead of the 1-D model.
int analyse_runs(const SpallCommand& o, const std::vector<Test>& tests,
                 const MetalDamageParams& p) {
  if (o.runs.size() != tests.size()) {
    throw sphield::core::InputError("--from-runs: give one run folder per --velocity");
  }
  std::vector<FlyerPlateResult> results;
  for (const auto& run : o.runs) {
    results.push_back(analyse_run(run, p.eos.reference_density, p.eos.sound_speed));
  }
  std::cout << "SPH runs (gauge: mean over the target's mid-plane particles near the axis; "
               "-sigma_xx is -sigma_yy there)\n";
  print_table(tests, results, std::cout);
  if (o.output.empty()) return 0;
  nlohmann::json j;
  j["material"] = o.material;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const auto& r = results[i];
    j["runs"].push_back({{"run", o.runs[i]},
                         {"velocity_m_s", tests[i].velocity},
                         {"spall_strength_pa", r.spall_strength},
                         {"peak_stress_pa", r.peak_stress},
                         {"peak_pressure_pa", r.peak_pressure},
                         {"time_s", r.time},
                         {"free_surface_velocity_m_s", r.free_surface_velocity}});
  }
  std::ofstream(o.output) << j.dump(1) << "\n";
  return 0;
}

// --fit: sigma*, B and eta0 by Nelder-Mead against the measured spall strengths.
MetalDamageParams fit_kinetics(const SpallCommand& o, const FlyerPlateSetup& base,
                               const std::vector<Test>& tests, MetalDamageParams p,
                               int& evaluations) {
  const auto apply = [&](const std::vector<double>& x) {
    MetalDamageParams q = p;
    q.nucleation_threshold = o.threshold_min * 1e9 + std::exp(x[0]);
    q.nucleation_rate = std::exp(x[1]);
    q.viscosity = std::exp(x[2]);
    return q;
  };
  const auto objective = [&](const std::vector<double>& x) {
    const double f = misfit(run_all(base, apply(x), tests), tests);
    std::cerr << fmt::format(
        "  sigma* {:.4g} GPa  B {:.4g} 1/(Pa s)  eta0 {:.4g} Pa s  misfit {:.4g}\n",
        o.threshold_min + std::exp(x[0]) / 1e9, std::exp(x[1]), std::exp(x[2]), f);
    return f;
  };
  const auto best =
      nelder_mead(objective,
                  {std::log(std::max(p.nucleation_threshold - o.threshold_min * 1e9, 1e6)),
                   std::log(p.nucleation_rate), std::log(p.viscosity)},
                  0.4, o.max_evaluations, evaluations);
  return apply(best);
}

// --derive: Lambda1 and D* from the runs.
void derive_dissipation(const FlyerPlateSetup& base, const std::vector<Test>& tests,
                        MetalDamageParams& p) {
  // Lambda1: the fracture heat int Lambda1 omega_dot^2 dt may not exceed half the work of
  // pore opening int (-p) d omega at the spall plane in any run.
  auto r = run_all(base, p, tests);
  double ratio = 0;
  for (const auto& ri : r) ratio = std::max(ratio, ri.fracture_heat_ratio);
  if (ratio > 0) {
    p.volume_damage_dissipation *= 0.5 / ratio;
    p.shear_damage_dissipation = p.volume_damage_dissipation;
  }
  // D*: the geometric mean of the largest specific dissipation away from the spall planes
  // (any run) and the smallest one on the planes of the runs that spall through
  // (omega >= 0.3), so that those planes fail and the bulk does not.
  r = run_all(base, p, tests);
  double bulk = 0, plane = std::numeric_limits<double>::infinity();
  for (const auto& ri : r) {
    bulk = std::max(bulk, ri.bulk_dissipation);
    if (ri.max_volume_damage >= 0.3) plane = std::min(plane, ri.spall_plane_dissipation);
  }
  if (std::isfinite(plane) && plane > bulk) {
    p.critical_dissipation = std::sqrt(plane * bulk);
  } else {
    std::cerr << "warning: no run spalls through, or its plane dissipates less than the bulk: D* "
                 "left infinite\n";
  }
}

void write_results(const SpallCommand& o, const FlyerPlateSetup& base,
                   const std::vector<Test>& tests, const std::vector<FlyerPlateResult>& results,
                   const MetalDamageParams& p, int evaluations) {
  nlohmann::json j;
  j["material"] = o.material;
  j["setup"] = {{"flyer_thickness_m", base.flyer_thickness},
                {"target_thickness_m", base.target_thickness},
                {"cell_size_m", base.cell_size},
                {"evaluations", evaluations}};
  j["constants"] = {{"nucleation_threshold_pa", p.nucleation_threshold},
                    {"nucleation_rate_per_pa_s", p.nucleation_rate},
                    {"viscosity_pa_s", p.viscosity},
                    {"volume_damage_dissipation_pa_s", p.volume_damage_dissipation},
                    {"critical_dissipation_j_kg",
                     std::isfinite(p.critical_dissipation) ? p.critical_dissipation : -1.0}};
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const auto& r = results[i];
    j["runs"].push_back({{"velocity_m_s", tests[i].velocity},
                         {"spall_measured_pa", tests[i].spall},
                         {"pressure_measured_pa", tests[i].pressure},
                         {"spall_strength_pa", r.spall_strength},
                         {"peak_stress_pa", r.peak_stress},
                         {"peak_pressure_pa", r.peak_pressure},
                         {"strain_rate_per_s", r.strain_rate},
                         {"max_volume_damage", r.max_volume_damage},
                         {"spall_plane_m", r.spall_plane},
                         {"spall_plane_dissipation_j_kg", r.spall_plane_dissipation},
                         {"bulk_dissipation_j_kg", r.bulk_dissipation},
                         {"failed_cells", r.failed_cells},
                         {"energy_error", r.energy_error},
                         {"time_s", r.time},
                         {"free_surface_velocity_m_s", r.free_surface_velocity},
                         {"gauge_pressure_pa", r.gauge_pressure},
                         {"gauge_stress_pa", r.gauge_stress}});
  }
  std::ofstream(o.output) << j.dump(1) << "\n";
}

int calibrate(const SpallCommand& o) {
  namespace g = sphield::core;
  const auto mat = sphield::solver::load_material(o.materials_dir, o.material);
  const auto* model = std::get_if<sphield::solver::MetalDamageModel>(&mat.model);
  if (!model) throw g::InputError(o.material + ": model must be metal_damage");
  MetalDamageParams p = model->params();
  p.critical_dissipation = std::numeric_limits<double>::infinity();  // no failure while fitting
  const std::vector<Test> tests = read_tests(o);
  FlyerPlateSetup base;
  base.flyer_thickness = g::parse_quantity(o.flyer, g::QuantityKind::length);
  base.target_thickness = g::parse_quantity(o.target, g::QuantityKind::length);
  base.cell_size = g::parse_quantity(o.cell, g::QuantityKind::length);
  if (!o.runs.empty()) return analyse_runs(o, tests, p);

  int evaluations = 0;
  if (o.fit) p = fit_kinetics(o, base, tests, p, evaluations);
  if (o.fit || o.derive) {
    derive_dissipation(base, tests, p);
  } else {
    p.critical_dissipation = model->params().critical_dissipation;
  }
  const auto results = run_all(base, p, tests);
  print_table(tests, results, std::cout);
  std::cout << fmt::format(
      "\nconstants: nucleation_threshold = \"{:.4g} GPa\", nucleation_rate = \"{:.4g} "
      "1/(Pa*s)\", viscosity = \"{:.4g} Pa*s\", volume_damage_dissipation = \"{:.4g} Pa*s\", "
      "critical_dissipation = \"{:.4g} J/kg\"\n",
      p.nucleation_threshold / 1e9, p.nucleation_rate, p.viscosity, p.volume_damage_dissipation,
      p.critical_dissipation);
  if (!o.output.empty()) write_results(o, base, tests, results, p, evaluations);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphield-calibrate-spall: fit the metal_damage spall constants to flyer-plate data",
               "sphield-calibrate-spall"};
  sphield::core::add_version_flag(app);
  SpallCommand o;
  add_options(app, o);
  return sphield::core::run_main(app, argc, argv, [&] { return calibrate(o); });
}
