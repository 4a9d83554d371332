// The material library: [material] and [eos] of every file, the elastic_plastic model's sections,
// and the dispatch to the models' readers. Every key is read through its declaration
// (material_keys.cpp).
#include "solver/materials/material_library.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/toml_reader.hpp"
#include "solver/materials/material_keys.hpp"

namespace sphield::solver {
namespace {

using core::DeclaredReader;
using core::TableReader;

ElasticPlasticParams read_elastic_plastic(const toml::table& root,
                                          const std::filesystem::path& file,
                                          const MieGruneisen& eos, bool hydro) {
  ElasticPlasticParams p;
  p.eos = eos;
  if (hydro) return p;
  const core::KeyTable& keys = elastic_plastic_keys();
  p.shear_modulus =
      section_reader(keys, required_section(root, file, keys, "elastic"), file, "elastic")
          .quantity("shear_modulus");
  p.yield_stress =
      section_reader(keys, required_section(root, file, keys, "plastic"), file, "plastic")
          .quantity("yield_stress");
  if (const auto* t = root["failure"].as_table()) {
    p.tension_cutoff = section_reader(keys, *t, file, "failure").quantity("tension_cutoff");
  }
  return p;
}

/// Unknown top-level sections are errors: the sections each model (as declared in the file)
/// reads.
void check_sections(const toml::table& root, const std::filesystem::path& file,
                    const std::string& model) {
  const std::vector<std::string> known = model_sections(model);
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    TableReader(root, file, "")
        .fail(name, fmt::format("unknown section for model \"{}\" (known: {})", model, list));
  }
}

const toml::table& common_section(const toml::table& root, const std::filesystem::path& file,
                                  const char* name) {
  const auto* t = root[name].as_table();
  if (!t) TableReader(root, file, "").fail(name, fmt::format("missing section [{}]", name));
  return *t;
}

// [eos] type = "ideal_gas" (model = "hydro" only), for the gas-dynamics verification problems.
ElasticPlasticModel read_ideal_gas(DeclaredReader& r, const Material& m) {
  if (m.model_name != "hydro") r.fail("type", "ideal_gas needs [material] model = \"hydro\"");
  for (const char* key : {"sound_speed", "hugoniot_slope", "gruneisen"}) {
    r.reject_unless(key, false, "type = \"mie_gruneisen\"");
  }
  ElasticPlasticParams params;
  params.eos.reference_density = m.density;
  params.ideal_gas = IdealGas{r.number("gamma")};
  return ElasticPlasticModel(params);
}

MieGruneisen read_mie_gruneisen(DeclaredReader& r, double density) {
  r.reject_unless("gamma", false, "type = \"ideal_gas\"");
  MieGruneisen eos;
  eos.reference_density = density;
  eos.sound_speed = r.quantity("sound_speed");
  eos.hugoniot_slope = r.number("hugoniot_slope");
  eos.gruneisen = r.number("gruneisen");
  return eos;
}

Material read_material_section(const toml::table& root, const std::filesystem::path& file,
                               const std::string& name) {
  DeclaredReader r(material_common_keys(), common_section(root, file, "material"), file, "material",
                   "material");
  Material m;
  m.name = r.string("name", name);
  m.model_name = r.string("model");
  m.density = r.quantity("density");
  return m;
}

}  // namespace

MieGruneisen read_mie_gruneisen(const toml::table& root, const std::filesystem::path& file,
                                double density) {
  DeclaredReader r(material_common_keys(), common_section(root, file, "eos"), file, "eos", "eos");
  if (r.string("type") != "mie_gruneisen") r.fail("type", "must be mie_gruneisen here");
  return read_mie_gruneisen(r, density);
}

Material load_material(const std::filesystem::path& materials_dir, const std::string& name,
                       const MaterialOptions& options) {
  const auto file = materials_dir / (name + ".toml");
  if (!std::filesystem::exists(file)) {
    throw core::InputError(
        fmt::format("{}: material '{}' not found (no such file)", file.string(), name));
  }
  const toml::table root = core::parse_toml_file(file);
  Material m = read_material_section(root, file, name);
  check_sections(root, file, m.model_name);
  if (m.model_name == "metal_damage" && !options.metal_model_override.empty() &&
      options.metal_model_override != "auto") {
    m.model_name = options.metal_model_override;
  }
  DeclaredReader eos_reader(material_common_keys(), common_section(root, file, "eos"), file, "eos",
                            "eos");
  if (eos_reader.string("type") == "ideal_gas") {
    m.model = read_ideal_gas(eos_reader, m);
    return m;
  }
  const MieGruneisen eos = read_mie_gruneisen(eos_reader, m.density);
  if (m.model_name == "hydro" || m.model_name == "elastic_plastic") {
    m.model = ElasticPlasticModel(read_elastic_plastic(root, file, eos, m.model_name == "hydro"));
  } else if (m.model_name == "metal_damage") {
    m.model = MetalDamageModel(read_metal_damage_params(root, file, eos));
  } else {
    m.model = CompositeDamageModel(
        read_composite_damage_params(root, file, eos, options.layup_angle_rad));
  }
  return m;
}

}  // namespace sphield::solver
