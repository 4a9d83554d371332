// sphield-layout CASE.toml -o LAYOUT.h5 [--vtk LAYOUT.vtu] [--set KEY=VALUE]... [--quiet]
//
// Reads a case, builds its particle layout (geometry/layout.hpp), writes the HDF5 layout
// (schema in geometry/README.md) and optionally a .vtu for ParaView. Prints a per-body table and
// any warnings on stderr. The layout records what it was made from (root attributes
// layout_fingerprint and layout_keys, core/layout_fingerprint.hpp). An output may not be an
// input (the case or mesh file) or a folder. Exit status: 0 done, 2 bad input (one line
// "error: ..."), 1 other failures (a full disk: the earlier file is kept).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "core/layout_fingerprint.hpp"
#include "core/particle_file.hpp"
#include "geometry/layout.hpp"
#include "geometry/vtu_writer.hpp"

namespace {

namespace geo = sphield::geometry;
namespace core = sphield::core;

std::string lattice_name(core::Lattice l) {
  switch (l) {
    case core::Lattice::square:
      return "square";
    case core::Lattice::hexagonal:
      return "hexagonal";
    case core::Lattice::cubic:
      return "cubic";
    case core::Lattice::close_packed:
      return "close_packed";
  }
  return "?";
}

std::string symmetry_name(core::Symmetry s) {
  switch (s) {
    case core::Symmetry::none:
      return "none";
    case core::Symmetry::half:
      return "half (x >= 0)";
    case core::Symmetry::quarter:
      return "quarter (x, y >= 0)";
  }
  return "?";
}

void print_table(const core::Case& c, const core::ParticleSet& p, const geo::LayoutReport& r) {
  const bool planar = c.dimension == core::Dimension::planar;
  fmt::print(stderr, "case '{}': {}, lattice {}, spacing {:g} mm, symmetry {}, {} particles\n",
             c.name, core::to_string(c.dimension), lattice_name(c.lattice), c.spacing_m * 1e3,
             symmetry_name(c.symmetry), p.size());
  if (planar) fmt::print(stderr, "planar: masses and volumes are per metre of depth\n");
  fmt::print(stderr, "{:<12} {:<16} {:>10} {:>12} {:>13} {:>13} {:>10} {:>6} {:>9}\n", "body",
             "material", "particles", planar ? "mass kg/m" : "mass kg",
             planar ? "exact m^2" : "exact m^3", planar ? "lattice m^2" : "lattice m^3", "corr.",
             "rows", "pitch mm");
  for (const auto& b : r.bodies) {
    const std::string rows = b.particles_through_thickness > 0
                                 ? std::to_string(b.particles_through_thickness)
                                 : std::string("-");
    fmt::print(stderr,
               "{:<12} {:<16} {:>10} {:>12.5g} {:>13.6g} {:>13.6g} {:>10.6f} {:>6} {:>9.4f}\n",
               b.name, b.material, b.particles, b.mass_kg, b.exact_volume_m3, b.lattice_volume_m3,
               b.volume_correction, rows, b.stacking_pitch_m * 1e3);
  }
}

int run(int argc, char** argv) {
  CLI::App app{
      "sphield-layout: turns a shield case (TOML) into an SPH particle layout (HDF5).\n"
      "Geometry through CGAL: plate layers, a sphere, cylinder or mesh projectile;\n"
      "2-D planar, 2-D axisymmetric or 3-D (with half/quarter symmetry).",
      "sphield-layout"};
  std::filesystem::path case_file;
  std::filesystem::path output;
  std::filesystem::path vtk;
  std::vector<std::string> overrides;
  bool quiet = false;
  app.add_option("CASE", case_file, "Case file (TOML)")->required();
  app.add_option("-o,--output", output, "Layout file to write (HDF5)")->required();
  app.add_option("--vtk", vtk, "Also write the layout as a VTK .vtu file (ParaView)");
  app.add_option(
         "--set", overrides,
         "Override a case key after reading the file, e.g. --set projectile.diameter=\"4 mm\""
         " (repeatable; checked like the file)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_flag("-q,--quiet", quiet, "Print only warnings and errors");
  sphield::core::add_version_flag(app);
  if (const auto status = sphield::core::parse_command_line(app, argc, argv)) return *status;

  const auto start = std::chrono::steady_clock::now();
  const core::Case c = core::read_case(case_file, overrides);
  // An output must be a file name in an existing folder, and never one of the inputs (the case
  // or the mesh file: same inode) nor the other output.
  std::vector<std::pair<std::string, std::filesystem::path>> inputs = {{"CASE", case_file}};
  if (c.projectile.shape == core::ProjectileShape::mesh)
    inputs.emplace_back("projectile.file", c.projectile.mesh_file);
  for (const auto& [key, out] : {std::pair{"-o", output}, std::pair{"--vtk", vtk}}) {
    if (out.empty()) continue;
    const auto parent = out.parent_path();
    std::error_code ec;
    if (std::filesystem::is_directory(out, ec) || out.filename().empty()) {
      throw core::InputError(core::input_error_text(
          "", 0, key, out.string(), "is a directory; name the file to write in it"));
    }
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw core::InputError("output folder '" + parent.string() + "' does not exist");
    }
    for (const auto& [what, in] : inputs) {
      if (std::filesystem::equivalent(out, in, ec)) {
        throw core::InputError(core::input_error_text(
            "", 0, key, out.string(),
            "is the input " + what + " (" + in.string() + "); choose another output file"));
      }
    }
  }
  {
    std::error_code ec;
    if (!vtk.empty() && (vtk == output || std::filesystem::equivalent(vtk, output, ec))) {
      throw core::InputError(
          core::input_error_text("", 0, "--vtk", vtk.string(), "is also the -o file"));
    }
  }
  geo::LayoutReport report;
  const core::ParticleSet particles = geo::generate_layout(c, &report);
  // What the layout was made from, so that sphield-solve can refuse another case.
  const core::LayoutFingerprint fingerprint = core::layout_fingerprint(c);
  core::ParticleFileOptions file_options;
  file_options.root_text["layout_fingerprint"] = fingerprint.hash;
  file_options.root_text["layout_keys"] = fingerprint.text();
  core::write_particle_file(output, particles, file_options);
  if (!vtk.empty()) geo::write_vtu(vtk, particles);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!quiet) print_table(c, particles, report);
  for (const auto& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
  if (!quiet) {
    fmt::print(stderr, "wrote {}{} in {:.2f} s\n", output.string(),
               vtk.empty() ? std::string() : " and " + vtk.string(), seconds);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sphield::core::run_guarded([&] { return run(argc, argv); },
                                    {.ignore_file_size_signal = true});
}
