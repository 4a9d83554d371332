#include "solver/materials/material_library.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/toml_reader.hpp"

namespace sphield::solver {
namespace {

using core::QuantityKind;
using core::TableReader;

ElasticPlasticParams read_elastic_plastic(const toml::table& root,
                                          const std::filesystem::path& file,
                                          const MieGruneisen& eos, bool hydro) {
  ElasticPlasticParams p;
  p.eos = eos;
  if (hydro) return p;
  if (const auto* t = root["elastic"].as_table()) {
    TableReader r(*t, file, "elastic");
    p.shear_modulus = r.quantity("shear_modulus", QuantityKind::pressure);
    r.require_positive("shear_modulus", p.shear_modulus);
    r.allow("source");
    r.allow("notes");
    r.finish();
  } else {
    TableReader(root, file, "").fail("elastic", "missing section [elastic] (shear_modulus)");
  }
  if (const auto* t = root["plastic"].as_table()) {
    TableReader r(*t, file, "plastic");
    p.yield_stress = r.quantity("yield_stress", QuantityKind::pressure);
    r.require_non_negative("yield_stress", p.yield_stress);
    r.allow("source");
    r.allow("notes");
    r.finish();
  } else {
    TableReader(root, file, "").fail("plastic", "missing section [plastic] (yield_stress)");
  }
  if (const auto* t = root["failure"].as_table()) {
    TableReader r(*t, file, "failure");
    p.tension_cutoff = r.quantity("tension_cutoff", QuantityKind::pressure, 0.0);
    r.require_non_negative("tension_cutoff", p.tension_cutoff);
    r.allow("critical_dissipation");  // the metal_damage model's key (files run either model)
    r.allow("source");
    r.allow("notes");
    r.finish();
  }
  return p;
}

/// Unknown top-level sections are errors: the sections each model (as declared in the file) reads.
void check_sections(const toml::table& root, const std::filesystem::path& file,
                    const std::string& model) {
  std::vector<std::string> known = {"material", "eos"};
  if (model == "hydro" || model == "elastic_plastic" || model == "metal_damage") {
    known.insert(known.end(),
                 {"elastic", "plastic", "failure", "viscoplastic", "damage", "thermal"});
  } else {
    known.insert(known.end(), {"elastic", "laminate", "strength", "damage", "dissipation",
                               "failure", "thermal"});
  }
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    TableReader(root, file, "")
        .fail(name, fmt::format("unknown section for model \"{}\" (known: {})", model, list));
  }
}

}  // namespace

MieGruneisen read_mie_gruneisen(const toml::table& root, const std::filesystem::path& file,
                                double density) {
  const auto* t = root["eos"].as_table();
  if (!t) TableReader(root, file, "").fail("eos", "missing section [eos]");
  TableReader r(*t, file, "eos");
  r.choice("type", {"mie_gruneisen"}, std::string("mie_gruneisen"));
  r.allow("source");
  r.allow("notes");
  MieGruneisen eos;
  eos.reference_density = density;
  eos.sound_speed = r.quantity("sound_speed", QuantityKind::velocity);
  r.require_positive("sound_speed", eos.sound_speed);
  eos.hugoniot_slope = r.number("hugoniot_slope");
  r.require_range("hugoniot_slope", eos.hugoniot_slope, 0.0, 5.0);
  eos.gruneisen = r.number("gruneisen");
  r.require_range("gruneisen", eos.gruneisen, 0.0, 5.0);
  r.finish();
  return eos;
}

Material load_material(const std::filesystem::path& materials_dir, const std::string& name,
                       const MaterialOptions& options) {
  const auto file = materials_dir / (name + ".toml");
  if (!std::filesystem::exists(file)) {
    throw core::InputError(
        fmt::format("{}: material '{}' not found (no such file)", file.string(), name));
  }
  const toml::table root = core::parse_toml_file(file);
  const auto* mt = root["material"].as_table();
  if (!mt) TableReader(root, file, "").fail("material", "missing section [material]");
  TableReader r(*mt, file, "material");
  Material m;
  m.name = r.string("name", name);
  m.model_name =
      r.choice("model", {"hydro", "elastic_plastic", "metal_damage", "composite_damage"});
  m.density = r.quantity("density", QuantityKind::density);
  r.require_positive("density", m.density);
  r.allow("source");
  r.allow("notes");
  r.allow("description");
  r.finish();
  check_sections(root, file, m.model_name);
  if (m.model_name == "metal_damage" && !options.metal_model_override.empty() &&
      options.metal_model_override != "auto") {
    m.model_name = options.metal_model_override;
  }
  if (const auto* et = root["eos"].as_table();
      et && (*et)["type"].value_or(std::string()) == "ideal_gas") {
    if (m.model_name != "hydro")
      TableReader(*et, file, "eos").fail("type", "ideal_gas needs [material] model = \"hydro\"");
    TableReader er(*et, file, "eos");
    er.choice("type", {"ideal_gas"});
    er.allow("source");
    ElasticPlasticParams params;
    params.eos.reference_density = m.density;
    params.ideal_gas = IdealGas{er.number("gamma")};
    er.require_range("gamma", params.ideal_gas->gamma, 1.0001, 5.0);
    er.finish();
    m.model = ElasticPlasticModel(params);
    return m;
  }
  const MieGruneisen eos = read_mie_gruneisen(root, file, m.density);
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
