// sphield-calibrate-composite: fits the composite damage model's eq (15) thresholds and rates,
// the Onsager diagonal and D*^C (seed eqs 12-16) to the ply strengths by simulated dynamic
// uniaxial tests at the material-point level (see calibration.hpp for the procedure).
//
//   sphield-calibrate-composite materials/CFRP-AS4-3501-6.toml [--strain-rate 400]
//       [--peak-damage 0.005] [--residual 0.1] [--eq14-limit 0.05] [--markdown FILE] [--toml FILE]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <variant>

#include "calibration.hpp"
#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "solver/materials/material_library.hpp"

using namespace sphield;

namespace {

std::string markdown(const std::string& name, const tools::Calibration& c,
                     const tools::CalibrationOptions& o) {
  std::string s;
  s += fmt::format(
      "Material `{}`; reference strain rate {:g} /s; targets: peak stress = strength, damage at "
      "the peak "
      "{:g}, failure (D^C = D*^C) when the stress has fallen to {:g} x peak (tension and shear "
      "modes; "
      "compression uses the tension mode's Onsager entry); eq (14) term <= {:g} x strength at "
      "failure.\n\n",
      name, o.strain_rate, o.peak_damage, o.residual, o.eq14_limit);
  s += fmt::format("D*^C = {:.4g} J/kg\n\n", c.critical_dissipation);
  s += "| mode | E (GPa) | strength X (MPa) | from | threshold (MPa) | B (1/(Pa s)) | A_kk (Pa s) "
       "| peak (MPa) | "
       "strain at peak | omega at peak | failure (us) | stress at failure / peak |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : c.modes) {
    const auto& r = m.at_reference;
    const double last = r.stress.empty() ? 0.0 : r.stress.back();
    s += fmt::format(
        "| {} | {:.2f} | {:.1f} | {} | {:.1f} | {:.4g} | {:.4g} | {:.1f} | {:.5f} | {:.3f} | {} | "
        "{:.3f} |\n",
        m.mode.name, m.mode.modulus / 1e9, m.mode.target / 1e6, m.mode.target_rule,
        m.threshold / 1e6, m.rate, m.onsager, r.peak_stress / 1e6, r.strain_at_peak,
        r.damage_at_peak,
        r.failure_time > 0 ? fmt::format("{:.2f}", r.failure_time * 1e6) : std::string("none"),
        r.peak_stress > 0 ? last / r.peak_stress : 0.0);
  }
  s += "\nPeak stress (MPa) against strain rate (the kinetics (15) are the model's only rate "
       "dependence):\n\n| mode |";
  const auto& rs0 = c.modes.front().rate_sensitivity;
  for (const auto& [rate, peak] : rs0) s += fmt::format(" {:g} /s |", rate);
  s += "\n|---|";
  for (std::size_t i = 0; i < rs0.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& m : c.modes) {
    s += "| " + m.mode.name + " |";
    for (const auto& [rate, peak] : m.rate_sensitivity) s += fmt::format(" {:.1f} |", peak / 1e6);
    s += "\n";
  }
  return s;
}

std::string toml_snippet(const tools::Calibration& c, const tools::CalibrationOptions& o) {
  std::string d = "[damage]\n", a = "[dissipation]\n";
  const char* planes[] = {"12", "13", "23"};
  for (const auto& m : c.modes) {
    const int k = m.mode.component;
    if (k < 3) {
      const char* kind = m.mode.sign > 0 ? "tensile" : "compressive";
      d += fmt::format("{}_threshold_{} = \"{:.6g} MPa\"\n", kind, k + 1, m.threshold / 1e6);
      d += fmt::format("{}_rate_{} = \"{:.6g} 1/(Pa*s)\"\n", kind, k + 1, m.rate);
      if (m.mode.sign > 0)
        a += fmt::format("onsager_{0}{0}{0}{0} = \"{1:.6g} Pa*s\"\n", k + 1, m.onsager);
    } else {
      d += fmt::format("shear_threshold_{} = \"{:.6g} MPa\"\n", planes[k - 3], m.threshold / 1e6);
      d += fmt::format("shear_rate_{} = \"{:.6g} 1/(Pa*s)\"\n", planes[k - 3], m.rate);
      // The matrix entry is 2 A_ijij (d_F = ... + 2 A1212 w12^2).
      a += fmt::format("onsager_{0}{0} = \"{1:.6g} Pa*s\"\n", planes[k - 3], 0.5 * m.onsager);
    }
  }
  const std::string src = fmt::format(
      "source = \"tools/calibrate-composite at {:g} /s: peak = strength, omega at peak {:g}, "
      "failure at {:g} x peak, "
      "eq (14) term <= {:g} x strength (materials/README.md)\"\n",
      o.strain_rate, o.peak_damage, o.residual, o.eq14_limit);
  return d + src + "\n" + a + src + "\n[failure]\n" +
         fmt::format("critical_dissipation = \"{:.6g} J/kg\"\n", c.critical_dissipation) + src;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibrate the composite damage model (seed eqs 12-16) on simulated dynamic uniaxial tests",
      "sphield-calibrate-composite"};
  core::add_version_flag(app);
  std::string file, md_out, toml_out;
  tools::CalibrationOptions opt;
  app.add_option("material", file, "material file (model = \"composite_damage\")")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--strain-rate", opt.strain_rate, "reference strain rate (1/s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--peak-damage", opt.peak_damage, "damage at the peak stress")
      ->check(CLI::Range(1e-3, 0.9));
  app.add_option("--residual", opt.residual,
                 "failure when the stress has fallen to this fraction of the peak")
      ->check(CLI::Range(1e-3, 0.99));
  app.add_option("--eq14-limit", opt.eq14_limit,
                 "largest eq (14) term at failure, fraction of the strength")
      ->check(CLI::Range(1e-4, 0.5));
  app.add_option("--steps", opt.steps_to_strength, "strain steps up to the strength strain")
      ->check(CLI::Range(50, 100000));
  app.add_option("--markdown", md_out, "write the results table (Markdown) here");
  app.add_option("--toml", toml_out, "write the [damage], [dissipation], [failure] sections here");
  return core::run_main(app, argc, argv, [&] {
    const std::filesystem::path path(file);
    const auto material = solver::load_material(path.parent_path(), path.stem().string());
    const auto* model = std::get_if<solver::CompositeDamageModel>(&material.model);
    if (!model) throw core::InputError(file + ": [material].model is not \"composite_damage\"");
    std::cerr << "calibrating " << material.name << " at " << opt.strain_rate << " /s ...\n";
    const auto cal = tools::calibrate(model->params(), opt);
    const std::string md = markdown(material.name, cal, opt);
    const std::string snippet = toml_snippet(cal, opt);
    std::cout << md << "\n" << snippet;
    if (!md_out.empty()) std::ofstream(md_out) << md;
    if (!toml_out.empty()) std::ofstream(toml_out) << snippet;
    return 0;
  });
}
