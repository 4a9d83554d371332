#pragma once
// Synthetic toolchain outputs for the report tests: run directories (snapshots written with
// core::write_particle_file, summary.json, post.json, post/rear_wall_damage.csv) and a study
// directory (study.json, curve.csv, cases/<id>/run/), in the formats of docs/outputs.md, with a
// made-up but plausible impact: the projectile and the bumper's centre fly on as a spreading debris
// cloud, the bumper fails near the axis and is damaged around it, a composite layer (if any)
// takes damage-tensor components, the rear wall bulges.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "core/particle_file.hpp"
#include "core/particle_set.hpp"

namespace sphield::reports::testing {

namespace fs = std::filesystem;
using core::Dimension;
using core::ParticleSet;

inline void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct SyntheticLayer {
  std::string name;
  std::string material;
  double thickness_m = 0;
  double gap_m = 0;
  double width_m = 0;
};

struct SyntheticCase {
  std::string name = "synthetic";
  Dimension dimension = Dimension::axisymmetric;
  double spacing_m = 0.5e-3;
  double end_time_s = 10e-6;
  double diameter_m = 4e-3;
  double velocity_m_s = 3000;
  std::string projectile_material = "Al2017-T4";
  std::vector<SyntheticLayer> layers;
  int snapshots = 6;

  [[nodiscard]] std::string toml() const {
    std::string s = fmt::format(
        "[case]\nname = \"{}\"\ndimension = \"{}\"\nspacing = \"{} mm\"\nend_time = \"{} us\"\n\n"
        "[projectile]\nmaterial = \"{}\"\nshape = \"sphere\"\ndiameter = \"{} mm\"\nvelocity = "
        "\"{} km/s\"\n"
        "angle = \"0 deg\"\nstandoff = \"0.5 mm\"\n",
        name, core::to_string(dimension), spacing_m * 1e3, end_time_s * 1e6, projectile_material,
        diameter_m * 1e3, velocity_m_s * 1e-3);
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const auto& l = layers[i];
      s += fmt::format(
          "\n[[layer]]\nname = \"{}\"\nmaterial = \"{}\"\nthickness = \"{} mm\"\nwidth = \"{} "
          "mm\"\n",
          l.name, l.material, l.thickness_m * 1e3, l.width_m * 1e3);
      if (i > 0) s += fmt::format("gap = \"{} mm\"\n", l.gap_m * 1e3);
    }
    return s;
  }
  [[nodiscard]] std::vector<double> fronts() const {
    std::vector<double> f;
    double front = 0;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      if (i > 0) front += layers[i - 1].thickness_m + layers[i].gap_m;
      f.push_back(front);
    }
    return f;
  }
};

/// Christiansen's Whipple geometry, scaled down and coarse: 1.5 mm bumper, 30 mm gap, 2 mm rear
/// wall.
inline SyntheticCase whipple_case() {
  SyntheticCase c;
  c.name = "synthetic-whipple";
  c.layers = {{"bumper", "Al6061-T6", 1.5e-3, 0, 40e-3},
              {"rear_wall", "Al2219-T87", 2e-3, 30e-3, 40e-3}};
  return c;
}

/// The seed's Al - CFRP - Al arrangement, planar and coarse.
inline SyntheticCase composite_case() {
  SyntheticCase c;
  c.name = "synthetic-al-cfrp-al";
  c.dimension = Dimension::planar;
  c.layers = {{"bumper", "Al7075-T6", 1.5e-3, 0, 40e-3},
              {"cfrp", "CFRP-AS4-3501-6", 3e-3, 10e-3, 50e-3},
              {"rear_wall", "Al7075-T6", 2e-3, 10e-3, 50e-3}};
  return c;
}

/// The snapshot at time t of the made-up impact.
inline ParticleSet synthetic_snapshot(const SyntheticCase& c, double t) {
  ParticleSet p;
  p.dimension = c.dimension;
  p.time_s = t;
  p.case_toml = c.toml();
  p.spacing_m = c.spacing_m;
  p.body_names = {"projectile"};
  p.material_names = {c.projectile_material};
  for (const auto& l : c.layers) {
    p.body_names.push_back(l.name);
    p.material_names.push_back(l.material);
  }
  for (const char* f : {"failed", "volume_damage", "shear_damage", "specific_dissipation",
                        "temperature", "damage_x", "damage_y", "damage_xy"}) {
    p.scalars[f] = {};
  }
  const double s = c.spacing_m;
  const bool axi = c.dimension == Dimension::axisymmetric;
  const double hit = 0.5e-3 / c.velocity_m_s;  // projectile reaches the bumper
  const double flight = std::max(t - hit, 0.0);
  const auto fronts = c.fronts();
  auto add = [&](int body, double x, double y, double vx, double vy, double damage, bool failed,
                 double composite) {
    const std::size_t i = p.size();
    p.resize(i + 1);
    p.position[i] = {x, y, 0};
    p.velocity[i] = {vx, vy, 0};
    const double element =
        axi ? 2 * std::numbers::pi * std::max(std::abs(x), 0.5 * s) * s * s : s * s;
    p.volume[i] = element;
    p.density[i] = 2700;
    p.mass[i] = 2700 * element;
    p.smoothing_length[i] = 1.3 * s;
    p.pressure[i] = 0;
    p.material[i] = body;
    p.body[i] = body;
    p.scalars["failed"].push_back(failed ? 1.0 : 0.0);
    p.scalars["volume_damage"].push_back(composite > 0 ? 0.0 : damage);
    p.scalars["shear_damage"].push_back(0.0);
    p.scalars["specific_dissipation"].push_back(damage * 1e4);
    p.scalars["temperature"].push_back(293 + 300 * damage);
    p.scalars["damage_x"].push_back(composite * damage);
    p.scalars["damage_y"].push_back(composite * 0.6 * damage);
    p.scalars["damage_xy"].push_back(-composite * 0.3 * damage);
  };
  const double r = 0.5 * c.diameter_m;
  const double centre = -(0.5e-3 + r);
  const int n = static_cast<int>(std::lround(r / s));
  const double v = c.velocity_m_s;
  // Projectile: intact before the hit, then a spreading cloud.
  for (int i = axi ? 0 : -n; i < n; ++i) {
    for (int j = -n; j < n; ++j) {
      const double x0 = (i + 0.5) * s, y0 = centre + (j + 0.5) * s;
      if (std::hypot(x0, y0 - centre) > r) continue;
      const double spread = 0.25 * v * x0 / r;
      const double vy = t > hit ? v * (0.75 + 0.05 * (y0 - centre) / r) : v;
      const double vx = t > hit ? spread : 0.0;
      add(0, x0 + vx * flight, y0 + v * std::min(t, hit) + vy * flight, vx, vy, t > hit ? 1.0 : 0.0,
          t > hit, 0.0);
    }
  }
  for (std::size_t k = 0; k < c.layers.size(); ++k) {
    const auto& l = c.layers[k];
    const int rows = static_cast<int>(std::lround(l.thickness_m / s));
    const int half = static_cast<int>(std::lround(0.5 * l.width_m / s));
    const bool composite = l.material.starts_with("CFRP");
    const double reached = hit + (fronts[k] - fronts[0]) / (0.75 * v);  // the debris arrives
    const double acted = std::max(t - reached, 0.0);
    for (int row = 0; row < rows; ++row) {
      for (int i = axi ? 0 : -half; i < half; ++i) {
        const double x0 = (i + 0.5) * s, y0 = fronts[k] + (row + 0.5) * s;
        const double lateral = std::abs(x0);
        double damage = 0;
        bool failed = false;
        double vx = 0, vy = 0, x = x0, y = y0;
        if (acted > 0) {
          if (k == 0 && lateral < 1.2 * r) {
            // The bumper's centre joins the cloud.
            failed = true;
            damage = 1;
            vy = 0.6 * v;
            vx = 0.3 * v * x0 / r;
            x += vx * acted;
            y += vy * acted;
          } else if (lateral < 2.5 * r) {
            damage = std::min(0.95,
                              (k == 0 ? 1.0 : 0.8) * (1.0 - (lateral - 1.2 * r) / (1.3 * r)) + 0.5);
            vy = k + 1 == c.layers.size() ? 150.0 * (1 - lateral / (2.5 * r)) : 0.0;
            y += vy * acted;
          } else {
            damage = 0.2 * std::exp(-(lateral - 2.5 * r) / r);
          }
        }
        add(static_cast<int>(k) + 1, x, y, vx, vy, damage, failed, composite ? 1.0 : 0.0);
      }
    }
  }
  return p;
}

inline nlohmann::json synthetic_post(const SyntheticCase& c, bool perforated) {
  nlohmann::json series = nlohmann::json::array();
  for (int k = 0; k < c.snapshots; ++k) {
    const double t = c.end_time_s * k / (c.snapshots - 1);
    series.push_back(
        {{"time_s", t},
         {"snapshot", fmt::format("{:06d}.h5", k)},
         {"failure_mode", "none"},
         {"fragments", 10 * k},
         {"rear_wall",
          {{"max_deflection_m", 1e-4 * k}, {"failed_fraction", perforated ? 0.01 * k : 0.0}}},
         {"debris_cloud", {{"mass_kg", 1e-4}}}});
  }
  return {
      {"perforated", perforated},
      {"failure_mode", perforated ? "perforation" : "none"},
      {"rear_wall",
       {{"failed_fraction", perforated ? 0.05 : 0.0},
        {"hole_diameter_m", perforated ? 2.5e-3 : 0.0},
        {"spall_mass_kg", perforated ? 2e-5 : 0.0},
        {"max_deflection_m", 5e-4}}},
      {"debris_cloud",
       {{"mass_kg", 1.2e-4},
        {"fragments", 42},
        {"leading_edge_velocity_m_s", 0.8 * c.velocity_m_s},
        {"radial_velocity_m_s", 0.25 * c.velocity_m_s},
        {"half_angle_deg", 17.5},
        {"reference_time_s", 0.5 * c.end_time_s}}},
      {"failure_time_s", perforated ? nlohmann::json(0.8 * c.end_time_s) : nlohmann::json(nullptr)},
      {"layers", nlohmann::json::array({{{"name", "bumper"},
                                         {"failure_mode", "perforation"},
                                         {"through_path", true},
                                         {"hole_diameter_m", 6e-3},
                                         {"spall_mass_kg", 0.0},
                                         {"max_deflection_m", 0.0},
                                         {"failed_fraction", 0.1}}})},
      {"thresholds",
       {{"damage_threshold", 0.9}, {"link_factor", 1.2}, {"velocity_threshold_m_s", 10.0}}},
      {"time_series", series},
      {"warnings", nlohmann::json::array()},
      {"sphield_version", "0.1.0"},
      {"git_revision", "bbbb222"}};  // the synthetic post-processor's build
}

/// Writes a complete run directory: snapshots, summary.json, post.json, post/rear_wall_damage.csv.
inline void write_synthetic_run(const fs::path& dir, const SyntheticCase& c, bool perforated,
                                bool with_post = true, const std::string& status = "completed") {
  fs::create_directories(dir / "snapshots");
  for (int k = 0; k < c.snapshots; ++k) {
    const double t = c.end_time_s * k / (c.snapshots - 1);
    core::write_particle_file(dir / "snapshots" / fmt::format("{:06d}.h5", k),
                              synthetic_snapshot(c, t));
  }
  const nlohmann::json summary = {
      {"particles", synthetic_snapshot(c, 0).size()},
      {"steps", 1234},
      {"simulated_time_s", c.end_time_s},
      {"wall_seconds", 12.5},
      {"threads", 2},
      {"particle_steps_per_second", 1.5e6},
      {"energy", {{"initial_j", 100.0}, {"final_j", 99.8}, {"relative_error", -0.002}}},
      {"momentum", {{"initial_kg_m_s", {0.0, 1.0, 0.0}}, {"final_kg_m_s", {0.0, 0.999, 0.0}}}},
      {"status", status},
      {"sphield_version", "0.1.0"},
      {"git_revision", "aaaa111"}};  // the synthetic solver's build
  write_text(dir / "summary.json", summary.dump(2));
  if (!with_post) return;
  write_text(dir / "post.json", synthetic_post(c, perforated).dump(2));
  std::string csv =
      "lateral_min_m,lateral_max_m,particles,mass_kg,failed_fraction,damaged_fraction,mean_damage,"
      "max_damage\n";
  const double half = 0.5 * c.layers.back().width_m;
  const int bins = 40;
  const double lo = c.dimension == Dimension::planar ? -half : 0.0;
  for (int b = 0; b < bins; ++b) {
    const double a = lo + (half - lo) * b / bins, z = lo + (half - lo) * (b + 1) / bins;
    const double mid = std::abs(0.5 * (a + z));
    const double failed = perforated && mid < 1.5e-3 ? 0.8 : 0.0;
    const double damaged = std::max(failed, std::exp(-mid / 4e-3));
    csv += fmt::format("{},{},{},{},{},{},{},{}\n", a, z, 4, 1e-5, failed, damaged, 0.7 * damaged,
                       damaged);
  }
  write_text(dir / "post" / "rear_wall_damage.csv", csv);
}

}  // namespace sphield::reports::testing
