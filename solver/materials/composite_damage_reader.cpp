// The composite_damage model's sections of a material file, read through their declarations
// (composite_damage_keys(), material_keys.cpp): kinds, defaults and ranges come from there; the
// checks that tie keys together (definite ply constants and Onsager matrix) are made here.
#include <fmt/format.h>

#include "solver/materials/composite_damage.hpp"
#include "solver/materials/material_keys.hpp"

namespace sphield::solver {
namespace {

using core::DeclaredReader;

DeclaredReader reader(const toml::table& root, const std::filesystem::path& file,
                      const std::string& section) {
  const core::KeyTable& keys = composite_damage_keys();
  return section_reader(keys, required_section(root, file, keys, section), file, section);
}

OrthotropicElasticity read_ply_elasticity(const toml::table& root,
                                          const std::filesystem::path& file) {
  DeclaredReader r = reader(root, file, "elastic");
  OrthotropicElasticity e;
  e.young_1 = r.quantity("young_modulus_1");
  e.young_2 = r.quantity("young_modulus_2");
  e.young_3 = r.quantity("young_modulus_3");
  e.shear_12 = r.quantity("shear_modulus_12");
  e.shear_13 = r.quantity("shear_modulus_13");
  e.shear_23 = r.quantity("shear_modulus_23");
  e.poisson_12 = r.number("poisson_ratio_12");
  e.poisson_13 = r.number("poisson_ratio_13");
  e.poisson_23 = r.number("poisson_ratio_23");
  if (!positive_definite(orthotropic_compliance(e))) {
    r.fail("poisson_ratio_23",
           "the ply constants are not positive definite (need nu_ij^2 < E_i/E_j and det > 0)");
  }
  return e;
}

Stacking read_stacking(const toml::table& root, const std::filesystem::path& file) {
  DeclaredReader r = reader(root, file, "laminate");
  const std::string s = r.string("stacking");
  if (s == "unidirectional") return Stacking::unidirectional;
  return s == "cross_ply" ? Stacking::cross_ply : Stacking::quasi_isotropic;
}

LaminaStrengths read_strengths(const toml::table& root, const std::filesystem::path& file) {
  DeclaredReader r = reader(root, file, "strength");
  LaminaStrengths s;
  s.tensile_1 = r.quantity("tensile_strength_1");
  s.compressive_1 = r.quantity("compressive_strength_1");
  s.tensile_2 = r.quantity("tensile_strength_2");
  s.compressive_2 = r.quantity("compressive_strength_2");
  s.tensile_3 = r.quantity("tensile_strength_3");
  s.compressive_3 = r.quantity("compressive_strength_3");
  s.shear_12 = r.quantity("shear_strength_12");
  s.shear_13 = r.quantity("shear_strength_13");
  s.shear_23 = r.quantity("shear_strength_23");
  return s;
}

// The constants of eq (15): per laminate axis, then per plane (laminate Voigt order 11, 22, 33, 12,
// 13, 23).
std::array<DamageKinetics, 6> read_kinetics(const toml::table& root,
                                            const std::filesystem::path& file) {
  DeclaredReader r = reader(root, file, "damage");
  std::array<DamageKinetics, 6> kinetics{};
  for (int a = 1; a <= 3; ++a) {
    auto& k = kinetics[static_cast<std::size_t>(a - 1)];
    k.tensile_threshold = r.quantity(fmt::format("tensile_threshold_{}", a));
    k.compressive_threshold = r.quantity(fmt::format("compressive_threshold_{}", a));
    k.tensile_rate = r.quantity(fmt::format("tensile_rate_{}", a));
    k.compressive_rate = r.quantity(fmt::format("compressive_rate_{}", a));
  }
  const char* planes[] = {"12", "13", "23"};
  for (std::size_t s = 0; s < 3; ++s) {
    auto& k = kinetics[3 + s];
    k.shear = true;
    k.tensile_threshold = r.quantity(fmt::format("shear_threshold_{}", planes[s]));
    k.tensile_rate = r.quantity(fmt::format("shear_rate_{}", planes[s]));
    k.compressive_threshold = k.tensile_threshold;
    k.compressive_rate = k.tensile_rate;
  }
  return kinetics;
}

// The Onsager matrix of eq (12), which must be positive semi-definite (d_F >= 0).
Mat6 read_onsager(const toml::table& root, const std::filesystem::path& file) {
  DeclaredReader r = reader(root, file, "dissipation");
  std::array<double, 9> a{};  // read in this order (the first bad key is reported)
  const char* names[] = {"1111", "2222", "3333", "1122", "1133", "2233", "1212", "1313", "2323"};
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = r.quantity(std::string("onsager_") + names[i]);
  const Mat6 onsager = onsager_matrix(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]);
  const double scale = std::max(onsager.cwiseAbs().maxCoeff(), 1e-300);
  if (min_eigenvalue(onsager) < -1e-12 * scale) {
    r.fail("onsager_1122",
           fmt::format("the Onsager matrix A is not positive semi-definite (smallest eigenvalue "
                       "{:.4g} Pa*s): d_F of eq (12) could be negative",
                       min_eigenvalue(onsager)));
  }
  return onsager;
}

}  // namespace

CompositeDamageParams read_composite_damage_params(const toml::table& root,
                                                   const std::filesystem::path& file,
                                                   const MieGruneisen& eos,
                                                   double layup_angle_rad) {
  CompositeDamageParams p;
  p.eos = eos;
  p.layup_angle = layup_angle_rad;
  p.ply = read_ply_elasticity(root, file);
  p.stacking = read_stacking(root, file);
  p.stiffness = laminate_stiffness(orthotropic_stiffness(p.ply), ply_angles(p.stacking));
  p.strengths = read_strengths(root, file);
  p.kinetics = read_kinetics(root, file);
  p.onsager = read_onsager(root, file);
  {
    DeclaredReader r = reader(root, file, "failure");
    p.critical_dissipation = r.quantity("critical_dissipation");
  }
  {
    DeclaredReader r = reader(root, file, "thermal");
    p.specific_heat = r.quantity("specific_heat");
    p.thermal_conductivity = r.quantity("thermal_conductivity");
    p.reference_temperature = r.quantity("reference_temperature");
  }
  return p;
}

}  // namespace sphield::solver
