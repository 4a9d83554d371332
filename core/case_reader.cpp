// The case reader. Every key is declared once in case_keys() (core/case_keys.cpp) with its kind,
// default, range and description; each section is read by a core::DeclaredReader, which takes
// the kind, default and range from there, so the user guide (generated from case_keys()) and the
// reader cannot disagree. Rules that tie keys together
// (lattice vs dimension, layer stacking, projectile placement, files that must exist) follow
// the per-key reading, each failing on the key the user has to change.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "core/case.hpp"
#include "core/input_error.hpp"
#include "core/install_paths.hpp"
#include "core/lattice.hpp"
#include "core/parameters.hpp"
#include "core/toml_reader.hpp"

namespace sphield::core {
namespace {

using Kind = QuantityKind;

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t";
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(blanks) - first + 1);
}

// ---- Enum names ----------------------------------------------------------------------------

template <typename Enum, std::size_t N>
using NameTable = std::array<std::pair<std::string_view, Enum>, N>;

constexpr NameTable<Lattice, 4> lattice_names{{{"square", Lattice::square},
                                               {"hexagonal", Lattice::hexagonal},
                                               {"cubic", Lattice::cubic},
                                               {"close_packed", Lattice::close_packed}}};
constexpr NameTable<ProjectileShape, 3> shape_names{{{"sphere", ProjectileShape::sphere},
                                                     {"cylinder", ProjectileShape::cylinder},
                                                     {"mesh", ProjectileShape::mesh}}};
constexpr NameTable<Symmetry, 3> symmetry_names{
    {{"none", Symmetry::none}, {"half", Symmetry::half}, {"quarter", Symmetry::quarter}}};
constexpr NameTable<KernelKind, 2> kernel_names{
    {{"cubic_spline", KernelKind::cubic_spline}, {"wendland_c2", KernelKind::wendland_c2}}};

template <typename Enum, std::size_t N>
Enum from_name(const NameTable<Enum, N>& table, const std::string& name) {
  for (const auto& [text, value] : table) {
    if (text == name) return value;
  }
  throw std::logic_error("case reader: '" + name + "' is declared as a choice but has no enum");
}

template <typename Enum, std::size_t N>
std::string name_of(const NameTable<Enum, N>& table, Enum value) {
  for (const auto& [text, v] : table) {
    if (v == value) return std::string(text);
  }
  throw std::logic_error("case reader: enum value without a name");
}

// ---- One section, read through its declarations --------------------------------------------

// message_prefix names the table in messages ("layer[2]"); section names its declarations
// ("layer[]"). Keys not declared for the section are rejected at once (core/parameters.hpp).
class SectionReader : public DeclaredReader {
 public:
  SectionReader(const toml::table& table, const std::filesystem::path& file,
                const std::string& message_prefix, std::string section)
      : DeclaredReader(case_key_table(), table, file, message_prefix, std::move(section)) {}
};

// ---- Rules on single keys ------------------------------------------------------------------

bool valid_material_name(const std::string& name) {
  if (name.empty() || !std::isalnum(static_cast<unsigned char>(name.front()))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
           c == '+';
  });
}

std::string read_material(SectionReader& r, const std::filesystem::path& materials_dir) {
  const std::string name = r.string("material");
  if (!valid_material_name(name)) {
    r.fail("material", "not a material name (letters, digits, '-', '_', '.', '+')");
  }
  const std::filesystem::path file = materials_dir / (name + ".toml");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    r.fail("material", "no material file '" + file.string() + "'");
  }
  return name;
}

std::string read_name(SectionReader& r) {
  const std::string name = r.string("name");
  if (trim(name).empty()) r.fail("name", "must not be empty");
  return name;
}

void reject_unless(const SectionReader& r, const std::string& name, bool used,
                   const std::string& where) {
  if (!used && r.has(name)) r.fail(name, "only used with " + where);
}

std::filesystem::path read_mesh_file(SectionReader& r, const std::filesystem::path& case_dir) {
  const std::filesystem::path given = r.string("file");
  std::string extension = given.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl" && extension != ".off" && extension != ".obj" && extension != ".ply") {
    r.fail("file", "must be an .stl, .off, .obj or .ply mesh");
  }
  if (given.is_relative()) {
    const std::filesystem::path normal = given.lexically_normal();
    if (!normal.empty() && *normal.begin() == "..") {
      r.fail("file", "must stay inside the case file's folder (or be an absolute path)");
    }
  }
  const std::filesystem::path resolved = (case_dir / given).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(resolved, ec)) {
    r.fail("file", "no such mesh file '" + resolved.string() + "'");
  }
  return resolved;
}

// ---- Sections ------------------------------------------------------------------------------

void read_case_section(const toml::table& table, const std::filesystem::path& file, Case& c) {
  SectionReader r(table, file, "case", "case");
  c.name = read_name(r);
  c.dimension = dimension_from_string(r.string("dimension"));
  c.spacing_m = r.quantity("spacing");
  c.end_time_s = r.quantity("end_time");
  const bool three_d = c.dimension == Dimension::three_d;
  c.lattice = from_name(lattice_names, r.string("lattice", three_d ? "cubic" : "square"));
  const bool lattice_3d = c.lattice == Lattice::cubic || c.lattice == Lattice::close_packed;
  if (lattice_3d != three_d) {
    r.fail("lattice", three_d ? "a 3d case needs cubic or close_packed"
                              : "a " + to_string(c.dimension) + " case needs square or hexagonal");
  }
  c.smoothing_length_factor = r.number("smoothing_length_factor");
  c.symmetry = from_name(symmetry_names, r.string("symmetry"));
  if (c.symmetry != Symmetry::none && !three_d) {
    r.fail("symmetry", "half and quarter models need case.dimension = \"3d\"");
  }
  c.min_particles_through_thickness =
      static_cast<int>(r.integer("min_particles_through_thickness"));
  c.max_particles = r.integer("max_particles");
}

void read_projectile_size(SectionReader& r, Projectile& p, const std::filesystem::path& case_dir) {
  const bool cylinder = p.shape == ProjectileShape::cylinder;
  const bool mesh = p.shape == ProjectileShape::mesh;
  reject_unless(r, "diameter", !mesh,
                "shape = \"sphere\" or \"cylinder\" (size a mesh with scale)");
  reject_unless(r, "length", cylinder, "shape = \"cylinder\"");
  reject_unless(r, "file", mesh, "shape = \"mesh\"");
  reject_unless(r, "scale", mesh, "shape = \"mesh\"");
  if (!mesh) p.diameter_m = r.quantity("diameter");
  if (cylinder) p.length_m = r.quantity("length");
  if (mesh) {
    p.mesh_file = read_mesh_file(r, case_dir);
    p.mesh_scale = r.quantity("scale");
  }
}

void read_projectile(const toml::table& table, const std::filesystem::path& file, Case& c) {
  SectionReader r(table, file, "projectile", "projectile");
  Projectile& p = c.projectile;
  p.material = read_material(r, c.materials_dir);
  p.shape = from_name(shape_names, r.string("shape"));
  read_projectile_size(r, p, file.parent_path());
  p.velocity_m_s = r.quantity("velocity");
  p.angle_rad = r.quantity("angle");
  if (p.angle_rad != 0.0 && c.dimension == Dimension::axisymmetric) {
    r.fail("angle",
           "must be 0 deg in an axisymmetric case (oblique impact needs case.dimension = \"3d\")");
  }
  if (p.angle_rad != 0.0 && c.symmetry != Symmetry::none) {
    r.fail("angle", "must be 0 deg with case.symmetry = \"" + to_string(c.symmetry) +
                        "\" (an oblique impact breaks the symmetry)");
  }
  p.standoff_m = r.quantity("standoff", c.spacing_m, /*check_range=*/false);
  if (!(p.standoff_m >= 0.0)) {
    r.fail("standoff",
           "must be >= 0: the projectile would start inside layer '" + c.layers.front().name + "'");
  }
}

Layer read_layer(SectionReader& r, const Case& c) {
  Layer layer;
  layer.name = read_name(r);
  if (layer.name == "projectile") r.fail("name", "'projectile' is the projectile's body name");
  for (const auto& earlier : c.layers) {
    if (earlier.name == layer.name) r.fail("name", "duplicate layer name");
  }
  layer.material = read_material(r, c.materials_dir);
  layer.thickness_m = r.quantity("thickness");
  layer.gap_m = r.quantity("gap", {}, /*check_range=*/false);
  if (c.layers.empty() && layer.gap_m != 0.0) {
    r.fail("gap",
           "must be 0 for the first layer, whose front face is the origin "
           "(the projectile's distance is projectile.standoff)");
  }
  if (!(layer.gap_m >= 0.0)) {
    r.fail("gap", "must be >= 0: a negative gap overlaps layer '" + c.layers.back().name + "'");
  }
  layer.width_m = r.quantity("width");
  layer.layup_angle_rad = r.quantity("layup_angle");
  layer.front_m = c.layers.empty() ? 0.0 : c.layers.back().rear_m() + layer.gap_m;
  return layer;
}

void read_layers(const std::vector<const toml::table*>& tables, const std::filesystem::path& file,
                 Case& c) {
  for (std::size_t i = 0; i < tables.size(); ++i) {
    SectionReader r(*tables[i], file, fmt::format("layer[{}]", i + 1), "layer[]");
    c.layers.push_back(read_layer(r, c));
  }
}

void read_solver(const toml::table& table, const std::filesystem::path& file, Case& c) {
  SolverSettings& s = c.solver;
  SectionReader r(table, file, "solver", "solver");
  s.kernel = from_name(kernel_names, r.string("kernel"));
  s.cfl = r.number("cfl");
  s.artificial_viscosity_alpha = r.number("artificial_viscosity_alpha");
  s.artificial_viscosity_beta = r.number("artificial_viscosity_beta");
  s.artificial_stress = r.boolean("artificial_stress");
  s.artificial_stress_epsilon = r.number("artificial_stress_epsilon");
  s.variable_smoothing_length = r.boolean("variable_smoothing_length");
  s.neighbour_skin = r.number("neighbour_skin");
  s.min_dt_s = r.quantity("min_dt");
  s.initial_temperature_k = r.quantity("initial_temperature");
  s.heat_conduction = r.number("heat_conduction");
  s.material_model = r.string("material_model");
  s.gradient_correction = r.boolean("gradient_correction");
  s.force_correction = r.boolean("force_correction");
  if (s.force_correction && !s.gradient_correction) {
    r.fail("force_correction",
           "needs solver.gradient_correction = true (it reuses that correction matrix)");
  }
  s.hourglass_stiffness = r.number("hourglass_stiffness");
  s.stop_when_settled = r.boolean("stop_when_settled");
  s.shock_heating = r.boolean("shock_heating");
  s.molten_spall = r.boolean("molten_spall");
  s.skip_resting_bodies = r.boolean("skip_resting_bodies");
  if (s.hourglass_stiffness > 0 &&
      (c.dimension == Dimension::axisymmetric || c.symmetry != Symmetry::none)) {
    r.fail("hourglass_stiffness",
           "works in planar and 3-D cases without symmetry planes only (case.dimension = \"" +
               to_string(c.dimension) + "\", case.symmetry = \"" + to_string(c.symmetry) + "\")");
  }
}

void read_output(const toml::table& table, const std::filesystem::path& file, OutputSettings& o) {
  SectionReader r(table, file, "output", "output");
  o.snapshot_every_s = r.quantity("snapshot_every");
  o.vtk = r.boolean("vtk");
  o.checkpoint_every_s = r.quantity("checkpoint_every");
}

// ---- The whole file ------------------------------------------------------------------------

// An override into an optional section the file leaves out (--set solver.cfl=0.2) needs the
// section to exist: add it empty.
void add_optional_sections(toml::table& root, const std::vector<std::string>& overrides) {
  for (const auto& assignment : overrides) {
    const std::string section(trim(assignment.substr(0, assignment.find_first_of(".="))));
    for (const auto& key : case_keys()) {
      if (key.path == section && key.type == "table" && key.default_value == "{}" &&
          !root.contains(section)) {
        root.insert(section, toml::table{});
      }
    }
  }
}

// Whether a declared key applies to this case (the projectile's shape-specific keys).
bool key_applies(const std::string& path, const Case& c) {
  const ProjectileShape shape = c.projectile.shape;
  if (path == "projectile.diameter") return shape != ProjectileShape::mesh;
  if (path == "projectile.length") return shape == ProjectileShape::cylinder;
  if (path == "projectile.file" || path == "projectile.scale")
    return shape == ProjectileShape::mesh;
  return true;
}

// The default of a key as a TOML value, for the resolved case.
void insert_default(toml::table& table, const KeyDeclaration& key, const toml::table& root,
                    const Case& c) {
  const std::string leaf = leaf_of(key.path);
  if (key.path == "case.lattice") {
    table.insert(leaf, to_string(c.lattice));
  } else if (key.path == "projectile.standoff") {  // one spacing, as the file wrote it
    table.insert(leaf, root["case"]["spacing"].value_or(std::string()));
  } else if (key.type == "quantity" || key.type == "string") {
    table.insert(leaf, key.default_value);
  } else if (key.type == "number") {
    table.insert(leaf, parse_bound(key.default_value, Kind::dimensionless));
  } else if (key.type == "integer") {
    table.insert(leaf, static_cast<std::int64_t>(std::stoll(key.default_value)));
  } else if (key.type == "bool") {
    table.insert(leaf, key.default_value == "true");
  }
}

// Writes every omitted key with its default into root, so the resolved case records the
// settings a run used even if a later version changes a default.
void add_defaults(toml::table& root, const Case& c) {
  for (const auto& key : case_keys()) {
    if (key.default_value.empty() || key.type == "table" || key.type == "array of tables" ||
        !key_applies(key.path, c)) {
      continue;
    }
    const std::string section(section_of(key.path));
    std::vector<toml::table*> tables;
    if (section == "layer[]") {
      for (auto& layer : *root["layer"].as_array()) tables.push_back(layer.as_table());
    } else {
      if (!root.contains(section)) root.insert(section, toml::table{});
      tables.push_back(root[section].as_table());
    }
    for (toml::table* table : tables) {
      if (!table->contains(leaf_of(key.path))) insert_default(*table, key, root, c);
    }
  }
}

Case read_case_table(toml::table root, const std::filesystem::path& file,
                     const std::vector<std::string>& overrides,
                     const std::filesystem::path& materials_dir) {
  add_optional_sections(root, overrides);
  for (const auto& assignment : overrides) apply_override(root, assignment, file);

  Case c;
  c.source = file;
  c.materials_dir = materials_dir;
  SectionReader sections(root, file, "", "");
  const toml::table* case_table = sections.table("case");
  const toml::table* projectile_table = sections.table("projectile");
  const std::vector<const toml::table*> layer_tables = sections.table_array("layer");
  const toml::table empty;
  const toml::table* solver_table = sections.table("solver");
  const toml::table* output_table = sections.table("output");

  read_case_section(*case_table, file, c);
  read_layers(layer_tables, file, c);
  read_projectile(*projectile_table, file, c);
  read_solver(solver_table != nullptr ? *solver_table : empty, file, c);
  read_output(output_table != nullptr ? *output_table : empty, file, c.output);

  check_case_size(c);
  add_defaults(root, c);
  std::ostringstream resolved;
  resolved << root << '\n';
  c.resolved_toml = resolved.str();
  return c;
}

}  // namespace

std::string to_string(Lattice lattice) { return name_of(lattice_names, lattice); }
std::string to_string(ProjectileShape shape) { return name_of(shape_names, shape); }
std::string to_string(Symmetry symmetry) { return name_of(symmetry_names, symmetry); }
std::string to_string(KernelKind kernel) { return name_of(kernel_names, kernel); }

// ---- Size and resolution checks before any lattice exists ---------------------------------

double estimated_body_particles(const Case& c, double u, double v, double w, double fill) {
  const int dims = spatial_dimension(c.dimension);
  const LatticePitch pitch = lattice_pitch(c.lattice, dims, c.spacing_m);
  const auto cells = [](double extent, double cell) { return std::max(1.0, extent / cell); };
  double sites = cells(u, pitch.lateral) * cells(w, pitch.stacking);
  if (dims == 3) sites *= cells(v, pitch.lateral);
  if (pitch.checkerboard) sites *= 0.5;
  return fill * sites;
}

namespace {

constexpr double pi = 3.14159265358979323846;

// The modelled lateral extents (u, v) of a body of width (diameter) d: the r >= 0 half in
// axisymmetric runs, the kept part with symmetry planes in 3-D.
std::pair<double, double> modelled_lateral(const Case& c, double d) {
  if (c.dimension == Dimension::axisymmetric) return {0.5 * d, 0.0};
  if (c.dimension == Dimension::planar) return {d, 0.0};
  return {c.symmetry == Symmetry::none ? d : 0.5 * d,
          c.symmetry == Symmetry::quarter ? 0.5 * d : d};
}

// Fraction of its bounding box a body fills: a disc (2-D) or a ball (3-D) in its square or
// cube, a cylinder or a disc plate in 3-D; rectangles (2-D cylinders and plates) fill it.
double fill_fraction(const Case& c, bool ball) {
  if (c.dimension != Dimension::three_d) return ball ? pi / 4.0 : 1.0;
  return ball ? pi / 6.0 : pi / 4.0;
}

std::string particles_text(double n) {
  if (std::isfinite(n) && n < 1e18) return fmt::format("about {:.3g}", n);
  return "more than 1e18";
}

}  // namespace

double estimated_particles(const Case& c) {
  if (!(c.spacing_m > 0)) return std::numeric_limits<double>::infinity();
  double total = 0.0;
  const Projectile& p = c.projectile;
  if (p.shape != ProjectileShape::mesh) {
    const auto [u, v] = modelled_lateral(c, p.diameter_m);
    const bool ball = p.shape == ProjectileShape::sphere;
    total +=
        estimated_body_particles(c, u, v, ball ? p.diameter_m : p.length_m, fill_fraction(c, ball));
  }
  for (const Layer& l : c.layers) {
    const auto [u, v] = modelled_lateral(c, l.width_m);
    total += estimated_body_particles(c, u, v, l.thickness_m, fill_fraction(c, false));
  }
  return total;
}

void check_case_size(const Case& c, double extra_particles, double projectile_width_m) {
  const std::string file = c.source.string();
  const auto fail = [&](const std::string& key, double value_m, const std::string& why) {
    throw InputError(input_error_text(file, 0, key, fmt::format("{:g} m", value_m), why));
  };
  const double estimate = estimated_particles(c) + extra_particles;
  if (!(estimate <= static_cast<double>(c.max_particles))) {
    fail("case.spacing", c.spacing_m,
         fmt::format("the layout would have {} particles, more than case.max_particles = {}; "
                     "coarsen the spacing, or raise the limit (--set case.max_particles=N) if the "
                     "machine has the memory",
                     particles_text(estimate), c.max_particles));
  }
  const double projectile_width =
      c.projectile.shape == ProjectileShape::mesh ? projectile_width_m : c.projectile.diameter_m;
  for (std::size_t k = 0; k < c.layers.size(); ++k) {
    const Layer& l = c.layers[k];
    const std::string key = fmt::format("layer[{}].width", k + 1);
    const double across = modelled_lateral(c, l.width_m).first / c.spacing_m;
    if (across < c.min_particles_through_thickness) {
      fail(
          key, l.width_m,
          fmt::format("layer '{}' is {:.3g} particle spacings {} at case.spacing = {:g} m; at "
                      "least case.min_particles_through_thickness = {} are needed",
                      l.name, across, c.dimension == Dimension::axisymmetric ? "in radius" : "wide",
                      c.spacing_m, c.min_particles_through_thickness));
    }
    if (projectile_width > l.width_m) {
      fail(key, l.width_m,
           fmt::format("layer '{}' is narrower than the projectile ({:g} m across): the projectile "
                       "would pass beside it and the rear-wall verdict would read that as a "
                       "perforation; make the layer wider",
                       l.name, projectile_width));
    }
  }
}

std::filesystem::path find_materials_dir(const std::filesystem::path& case_file) {
  if (const char* from_environment = std::getenv("SPHIELD_MATERIALS");
      from_environment != nullptr && *from_environment != '\0') {
    return from_environment;
  }
  std::error_code ec;
  const std::filesystem::path beside =
      (std::filesystem::absolute(case_file, ec).parent_path() / ".." / "materials")
          .lexically_normal();
  if (std::filesystem::is_directory(beside, ec)) return beside;
  // The installed library, relative to the executable (core/install_paths.hpp).
  const std::filesystem::path installed = installed_materials_dir();
  return installed.empty() ? beside : installed;
}

Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides,
               const std::filesystem::path& materials_dir) {
  return read_case_table(parse_toml_file(file), file, overrides, materials_dir);
}

Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return read_case(file, overrides, find_materials_dir(file));
}

Case read_case_text(const std::string& toml_text, const std::filesystem::path& source,
                    const std::vector<std::string>& overrides,
                    const std::filesystem::path& materials_dir) {
  return read_case_table(parse_toml_text(toml_text, source), source, overrides, materials_dir);
}

Case read_case_text(const std::string& toml_text, const std::filesystem::path& source,
                    const std::vector<std::string>& overrides) {
  return read_case_text(toml_text, source, overrides, find_materials_dir(source));
}

}  // namespace sphield::core
