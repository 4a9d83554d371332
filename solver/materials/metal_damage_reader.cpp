// The metal_damage model's sections of a material file, read through their declarations
// (metal_damage_keys(), material_keys.cpp): kinds and ranges come from there.
#include "solver/materials/material_keys.hpp"
#include "solver/materials/metal_damage.hpp"

namespace sphield::solver {
namespace {

core::DeclaredReader reader(const toml::table& root, const std::filesystem::path& file,
                            const std::string& section) {
  const core::KeyTable& keys = metal_damage_keys();
  return section_reader(keys, required_section(root, file, keys, section), file, section);
}

}  // namespace

MetalDamageParams read_metal_damage_params(const toml::table& root,
                                           const std::filesystem::path& file,
                                           const MieGruneisen& eos) {
  MetalDamageParams p;
  p.eos = eos;
  p.shear_modulus = reader(root, file, "elastic").quantity("shear_modulus");
  p.yield_stress = reader(root, file, "plastic").quantity("yield_stress");
  p.viscosity = reader(root, file, "viscoplastic").quantity("viscosity");
  {
    core::DeclaredReader r = reader(root, file, "damage");
    p.nucleation_threshold = r.quantity("nucleation_threshold");
    p.nucleation_rate = r.quantity("nucleation_rate");
    p.shear_threshold = r.quantity("shear_threshold");
    p.shear_rate = r.quantity("shear_rate");
    p.volume_damage_dissipation = r.quantity("volume_damage_dissipation");
    p.shear_damage_dissipation = r.quantity("shear_damage_dissipation");
  }
  {
    core::DeclaredReader r = reader(root, file, "thermal");
    p.specific_heat = r.quantity("specific_heat");
    p.thermal_conductivity = r.quantity("thermal_conductivity");
    p.volume_expansion = r.quantity("volume_expansion");
  }
  p.critical_dissipation = reader(root, file, "failure").quantity("critical_dissipation");
  return p;
}

}  // namespace sphield::solver
