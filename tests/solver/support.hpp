#pragma once
// Helpers for solver tests: programmatic cases, lattices and material files in a temp folder.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/particle_set.hpp"

namespace sphield::test {

namespace fs = std::filesystem;

/// A fresh temporary directory (removed at exit of the test process is not guaranteed).
inline fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sphield-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Writes test materials into dir: "gas" (ideal gas, gamma 1.4), "rubber" (Gray-Monaghan-Swift
/// 2001 rubber: E 1e7 Pa, nu 0.3975, rho 1), "elastic-plate" (E 2 MPa, nu 0.3975, rho 1000),
/// and copies the shipped library's Al6061-T6.
inline fs::path write_test_materials(const fs::path& dir) {
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / (name + ".toml")) << text;
  };
  write("gas",
        "[material]\nmodel = \"hydro\"\ndensity = \"1 kg/m^3\"\n[eos]\ntype = \"ideal_gas\"\ngamma "
        "= 1.4\n");
  // Linear elastic solid: bulk modulus K = E / (3 (1 - 2 nu)), shear G = E / (2 (1 + nu));
  // Mie-Grueneisen with s = 0 and Gamma = 0 is p = K mu / (1 + mu) ~ K mu for small strain.
  auto elastic = [&](const std::string& name, double E, double nu, double rho) {
    const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
    write(name, "[material]\nmodel = \"elastic_plastic\"\ndensity = \"" + std::to_string(rho) +
                    " kg/m^3\"\n"
                    "[eos]\nsound_speed = \"" +
                    std::to_string(std::sqrt(K / rho)) +
                    " m/s\"\nhugoniot_slope = 0.0\ngruneisen = 0.0\n"
                    "[elastic]\nshear_modulus = \"" +
                    std::to_string(G) + " Pa\"\n[plastic]\nyield_stress = \"1e30 Pa\"\n");
  };
  elastic("rubber", 1e7, 0.3975, 1.0);
  elastic("elastic-plate", 2e6, 0.3975, 1000.0);
  fs::copy_file(fs::path(SPHIELD_SOURCE_DIR) / "materials" / "Al6061-T6.toml",
                dir / "Al6061-T6.toml", fs::copy_options::overwrite_existing);
  return dir;
}

/// A case with one layer per body name (materials by name), no projectile body.
inline core::Case make_case(core::Dimension dim, double spacing, double end_time,
                            const std::vector<std::pair<std::string, std::string>>& bodies,
                            const fs::path& materials) {
  core::Case c;
  c.name = "test";
  c.dimension = dim;
  c.spacing_m = spacing;
  c.end_time_s = end_time;
  c.smoothing_length_factor = 1.3;
  c.materials_dir = materials;
  c.projectile.material = bodies.front().second;
  for (const auto& [name, mat] : bodies) {
    core::Layer l;
    l.name = name;
    l.material = mat;
    l.thickness_m = spacing;
    l.width_m = spacing;
    c.layers.push_back(l);
  }
  c.output.snapshot_every_s = end_time;
  c.solver.material_model = "elastic_plastic";  // the metals' simpler strength model
  return c;
}

/// Appends particles on a square lattice filling [x0, x1) x [y0, y1) where inside(x, y) holds.
template <class Inside>
void add_block(core::ParticleSet& ps, double x0, double x1, double y0, double y1, double dx,
               double rho, std::int32_t body, core::Vec3d velocity, Inside inside,
               bool axisymmetric = false) {
  for (double y = y0 + 0.5 * dx; y < y1; y += dx) {
    for (double x = x0 + 0.5 * dx; x < x1; x += dx) {
      if (!inside(x, y)) continue;
      const double vol = axisymmetric ? 2 * std::numbers::pi * x * dx * dx : dx * dx;
      ps.position.push_back({x, y, 0});
      ps.velocity.push_back(velocity);
      ps.mass.push_back(rho * vol);
      ps.volume.push_back(vol);
      ps.smoothing_length.push_back(1.3 * dx);
      ps.density.push_back(rho);
      ps.pressure.push_back(0);
      ps.material.push_back(body);
      ps.body.push_back(body);
    }
  }
}

inline core::ParticleSet empty_set(core::Dimension dim, const std::vector<std::string>& names,
                                   double dx) {
  core::ParticleSet ps;
  ps.dimension = dim;
  ps.body_names = names;
  ps.material_names = names;
  ps.spacing_m = dx;
  return ps;
}

}  // namespace sphield::test
