#pragma once
// The particle file's in-memory form: what a layout, a snapshot or a checkpoint holds.
// One array per field (SoA). Vectors always have three components; in 2-D (planar and
// axisymmetric) the third is zero. In axisymmetric files x is the radius r >= 0, y the axis,
// and volume/mass are those of the ring (2*pi*r*dA).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sphield::core {

enum class Dimension { planar, axisymmetric, three_d };
[[nodiscard]] std::string to_string(Dimension d);  // "planar" | "axisymmetric" | "3d"
[[nodiscard]] Dimension dimension_from_string(
    const std::string& s);  // throws std::invalid_argument
/// Spatial dimension of the particle lattice: 2 for planar/axisymmetric, 3 for 3d.
[[nodiscard]] int spatial_dimension(Dimension d);

using Vec3d = std::array<double, 3>;

struct ParticleSet {
  Dimension dimension = Dimension::planar;
  double time_s = 0.0;
  std::string case_toml;                    // the resolved case, as TOML text
  std::vector<std::string> body_names;      // by body id ("projectile", layer names)
  std::vector<std::string> material_names;  // by material id ("Al7075-T6", ...)
  double spacing_m = 0.0;                   // initial lattice spacing

  std::vector<Vec3d> position;           // m
  std::vector<Vec3d> velocity;           // m/s
  std::vector<double> mass;              // kg
  std::vector<double> volume;            // m^3
  std::vector<double> smoothing_length;  // m
  std::vector<double> density;           // kg/m^3
  std::vector<double> pressure;          // Pa
  std::vector<std::int32_t> material;    // id into material_names
  std::vector<std::int32_t> body;        // id into body_names

  /// Further per-particle scalar fields by full name (snapshots): "specific_internal_energy",
  /// "volume_damage", "shear_damage", "temperature", "specific_dissipation", "failed" (0/1),
  /// "damage_x", "damage_y", "damage_xy", "plastic_strain", "sound_speed", ...
  std::map<std::string, std::vector<double>> scalars;
  /// Further per-particle 6-component symmetric tensors (xx, yy, zz, xy, xz, yz):
  /// "deviatoric_stress", ...
  std::map<std::string, std::vector<std::array<double, 6>>> tensors;

  [[nodiscard]] std::size_t size() const { return mass.size(); }
  /// Resizes the base fields (position ... body) to n particles, new entries zero;
  /// scalars/tensors are not touched.
  void resize(std::size_t n);
  /// Throws std::logic_error if any field's length differs from size().
  void check_consistent() const;
};

inline constexpr int particle_schema_version = 1;

}  // namespace sphield::core
