#pragma once
// The material library: materials/<NAME>.toml -> a material model (see materials/README.md).
// [material].model picks the model; each model reads its own sections strictly (unknown keys
// are errors naming file, key and line).
#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <variant>

#include "solver/materials/composite_damage.hpp"
#include "solver/materials/elastic_plastic.hpp"
#include "solver/materials/metal_damage.hpp"

namespace sphield::solver {

/// The closed set of models (a std::variant: one loop per material group).
using MaterialModel = std::variant<ElasticPlasticModel, MetalDamageModel, CompositeDamageModel>;

struct MaterialOptions {
  double layup_angle_rad = 0;  // composites: fibre direction of this layer
  /// Non-empty: a metal_damage material runs this model ("elastic_plastic" | "hydro") instead.
  std::string metal_model_override;
};

struct Material {
  std::string name;
  std::string model_name;  // "hydro" | "elastic_plastic" | "metal_damage" | "composite_damage"
  double density = 0;      // kg/m^3
  MaterialModel model{ElasticPlasticModel(ElasticPlasticParams{})};
};

/// Reads materials_dir/<name>.toml. Throws core::InputError.
[[nodiscard]] Material load_material(const std::filesystem::path& materials_dir,
                                     const std::string& name, const MaterialOptions& options = {});

/// Reads the [eos] section (type = "mie_gruneisen") of a material file; rho0 = density.
[[nodiscard]] MieGruneisen read_mie_gruneisen(const toml::table& root,
                                              const std::filesystem::path& file, double density);

}  // namespace sphield::solver
