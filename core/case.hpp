#pragma once
// A case: the shield, the threat, the resolution and the solver/output settings, in SI.
// Read from TOML by read_case() (core/case_reader.cpp) through the keys declared once, with
// their unit kind, default and range, in case_keys() (core/case_keys.cpp); it rejects unknown
// keys and applies --set overrides through the same checks. The key names are a user contract
// (docs/case-reference.md): extend, never rename.
#include <filesystem>
#include <string>
#include <vector>

#include "core/parameters.hpp"
#include "core/particle_set.hpp"
#include "core/units.hpp"

namespace sphield::core {

enum class Lattice { square, hexagonal, cubic, close_packed };
enum class ProjectileShape { sphere, cylinder, mesh };
enum class Symmetry { none, half, quarter };  // 3-D only: keep x >= 0 (half), x,y >= 0 (quarter)
enum class KernelKind { cubic_spline, wendland_c2 };
// The names used in case files ("close_packed", "wendland_c2", ...).
[[nodiscard]] std::string to_string(Lattice lattice);
[[nodiscard]] std::string to_string(ProjectileShape shape);
[[nodiscard]] std::string to_string(Symmetry symmetry);
[[nodiscard]] std::string to_string(KernelKind kernel);

struct Layer {
  std::string name;      // body name; the last layer is the rear wall
  std::string material;  // materials/<material>.toml
  double thickness_m = 0;
  double gap_m = 0;            // from the previous layer's rear face (first layer: 0)
  double width_m = 0;          // lateral extent (diameter in axisymmetric and 3d)
  double layup_angle_rad = 0;  // composite fibre direction from the lateral axis, in-plane
  // Derived by the reader: front face position along the stacking axis (first layer at 0).
  double front_m = 0;
  [[nodiscard]] double rear_m() const { return front_m + thickness_m; }
};

struct Projectile {
  std::string material;
  ProjectileShape shape = ProjectileShape::sphere;
  double diameter_m = 0;
  double length_m = 0;              // cylinder only (axis along the velocity)
  std::filesystem::path mesh_file;  // mesh only, resolved relative to the case file
  double mesh_scale = 1.0;  // mesh only: file units -> m (case key: scale = "1 mm" gives 1e-3)
  double velocity_m_s = 0;  // speed
  double angle_rad = 0;     // from the shield normal, tilted towards +x
  double standoff_m = 0;    // gap from the projectile's leading point to the first layer
  // Placement (for the layout): the projectile's leading point, its largest coordinate along
  // the stacking axis, sits at -standoff_m, on the line through the lateral origin; its centre
  // is at -(standoff_m + extent), extent being the centre-to-leading-point distance along that
  // axis (sphere: d/2; cylinder tilted by angle: L/2 cos(angle) + d/2 sin(angle)). So with
  // standoff >= 0 no projectile starts inside a layer, at any angle.
};

struct SolverSettings {
  KernelKind kernel = KernelKind::wendland_c2;
  double cfl = 0.3;
  double artificial_viscosity_alpha = 1.0;
  double artificial_viscosity_beta = 2.0;
  bool artificial_stress = true;  // Gray-Monaghan-Swift (2001)
  double artificial_stress_epsilon = 0.3;
  bool variable_smoothing_length = true;
  double neighbour_skin = 0.2;  // fraction of the support radius
  double min_dt_s = 1e-14;      // below this the run stops as unstable
  double initial_temperature_k = 293.0;
  /// Factor on the materials' thermal conductivity (1: theirs, 0: no conduction).
  double heat_conduction = 1.0;
  /// "auto": each material's own [material].model; "elastic_plastic" / "hydro": every metal
  /// (metal_damage material) runs that simpler model instead (verification, comparisons).
  std::string material_model = "auto";
  /// Randles-Libersky normalisation of the velocity gradient. Off by default: on free surfaces of
  /// hypervelocity debris a near-singular correction matrix destabilised runs.
  bool gradient_correction = false;
  /// Momentum and energy equations as the virtual-power partner of the corrected velocity
  /// gradient: F_ij = V_i V_j (sigma_i C_i + sigma_j C_j) grad W_ij, de_i = sigma_i : L_i / rho_i
  /// (antisymmetric per pair: momentum and energy stay conserved). Removes the plain sum's
  /// free-surface own-stress term, which softens a bent plate by O(h / H). Needs
  /// gradient_correction.
  bool force_correction = false;
  /// Hourglass control relative to the initial configuration (after Ganzenmueller 2015, CMAME
  /// 286: 87): a pair spring on the part of the pair's separation that the particles' mean
  /// deformation gradient does not explain, delta_ij = x_ij - (F_i + F_j)/2 X_ij, of stiffness
  /// xi G V_i V_j W(|X_ij|) / |X_ij|^2 for pairs of one body that were neighbours at the start.
  /// Zero for any deformation quadratic in X, so it stiffens only the zero-energy (zig-zag)
  /// modes of the nodal-integrated gradient. For structures with moderate deformation (the
  /// reference configuration must stay meaningful); 0 = off. Planar and 3-D without symmetry.
  double hourglass_stiffness = 0;
  /// End the run once the rear wall's verdict is settled (solver/verdict_monitor.hpp).
  bool stop_when_settled = false;
  bool shock_heating = true;  // metal temperature takes the artificial viscosity's heating
  /// Molten metal (T at or above its melting curve) carries at most a tenth of its spall
  /// strength ([failure].tension_cutoff) as hydrostatic tension (metal_damage model).
  bool molten_spall = true;
  /// Bodies at rest (no velocity, stress or rate, uniform state) skip the pair passes until a
  /// particle of another body comes within list reach (Simulation::rest_bodies): their rates
  /// are exactly zero meanwhile, so the results are the same bit for bit.
  bool skip_resting_bodies = true;
};

struct OutputSettings {
  double snapshot_every_s = 1e-6;
  bool vtk = true;
  double checkpoint_every_s = 0;  // 0: at each snapshot
};

struct Case {
  std::filesystem::path source;  // the file it came from
  std::string name;
  Dimension dimension = Dimension::axisymmetric;
  double spacing_m = 0;
  double end_time_s = 0;
  Lattice lattice = Lattice::square;
  double smoothing_length_factor = 1.3;  // h = factor * spacing
  Symmetry symmetry = Symmetry::none;
  int min_particles_through_thickness = 2;  // below: error; below 4: warning
  long long max_particles = 10'000'000;     // estimated layout size above which it is refused
  Projectile projectile;
  std::vector<Layer> layers;  // front to back
  SolverSettings solver;
  OutputSettings output;
  std::filesystem::path materials_dir;  // where materials/<name>.toml are found
  std::string resolved_toml;            // the case after overrides, as TOML text, with
                                        // every omitted key written with its default
};

/// Reads a case file and applies overrides "KEY=VALUE" (KEY a TOML path such as
/// projectile.diameter or layer.1.thickness, VALUE TOML or a bare string) through the same
/// checks. Throws InputError with one line naming file, key (with line) and value.
/// materials_dir: explicit, else $SPHIELD_MATERIALS, else <case dir>/../materials, else the
/// installed/source materials folder.
[[nodiscard]] Case read_case(const std::filesystem::path& file,
                             const std::vector<std::string>& overrides = {});
/// The same from TOML text (source names the file in messages).
[[nodiscard]] Case read_case_text(const std::string& toml_text, const std::filesystem::path& source,
                                  const std::vector<std::string>& overrides = {});
/// The same with an explicit materials folder (instead of find_materials_dir()).
[[nodiscard]] Case read_case(const std::filesystem::path& file,
                             const std::vector<std::string>& overrides,
                             const std::filesystem::path& materials_dir);
[[nodiscard]] Case read_case_text(const std::string& toml_text, const std::filesystem::path& source,
                                  const std::vector<std::string>& overrides,
                                  const std::filesystem::path& materials_dir);

/// Every key of a case file, sections included ("case" of type "table", "layer" of type
/// "array of tables"), declared once in core/case_keys.cpp (KeyDeclaration: core/parameters.hpp);
/// the reader takes kinds, defaults, choices and ranges from it and the user guide is
/// generated from it.
[[nodiscard]] const std::vector<KeyDeclaration>& case_keys();
[[nodiscard]] const KeyTable& case_key_table();

/// The layout's particle count, estimated from the geometry before any lattice exists: per
/// body, the lattice sites of its modelled bounding box (at least one per axis; the 2-D
/// lattice of the case's dimension, the r >= 0 half in axisymmetric runs, the kept part with
/// symmetry planes) times the fraction of the box the body fills (a sphere pi/6 in 3-D).
/// A mesh projectile counts 0 here (its size is known once it is read; layout.cpp adds it).
[[nodiscard]] double estimated_particles(const Case& c);
/// The same for one body whose modelled bounding box has extents (u, v, w) (v unused in 2-D).
[[nodiscard]] double estimated_body_particles(const Case& c, double u, double v, double w,
                                              double fill);
/// Refuses, with an InputError naming the key to change, a case whose layout would be too big
/// (estimated_particles() + extra_particles > case.max_particles), a layer fewer than
/// case.min_particles_through_thickness particles wide (its modelled width: the radius in
/// axisymmetric runs), or a projectile wider than a layer (it would pass beside the layer and
/// the rear-wall verdict would read it as a perforation). projectile_width_m: the projectile's
/// lateral size when the reader cannot know it (a mesh), else 0. read_case() and
/// generate_layout() both call it.
void check_case_size(const Case& c, double extra_particles = 0, double projectile_width_m = 0);

/// Locates the materials folder (see read_case) for a case file.
[[nodiscard]] std::filesystem::path find_materials_dir(const std::filesystem::path& case_file);

}  // namespace sphield::core
