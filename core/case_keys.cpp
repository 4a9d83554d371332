// The keys of a case file, declared once: the case reader (case_reader.cpp) reads each through
// its declaration and docs/case-reference.md is generated from them (case_reference.cpp).
#include <utility>
#include <vector>

#include "core/case.hpp"
#include "core/parameters.hpp"

namespace sphield::core {
namespace {

using Kind = QuantityKind;

constexpr Kind none = Kind::dimensionless;

// Sections.
std::vector<KeyDeclaration> section_keys() {
  return {
      {"case", none, "table", "", "", "The run: name, dimension, resolution and end time."},
      {"projectile", none, "table", "", "", "The threat: material, shape, size, speed, angle."},
      {"layer", none, "array of tables", "", "",
       "The shield's layers, front to back; the last one is the rear wall."},
      {"solver", none, "table", "{}", "", "SPH solver settings (all optional)."},
      {"output", none, "table", "{}", "", "What a run writes and how often (all optional)."},
  };
}

// [case]
std::vector<KeyDeclaration> case_section_keys() {
  return {
      {"case.name", none, "string", "", "", "Case name, used in output metadata and reports."},
      {"case.dimension", none, "string", "axisymmetric", "planar|axisymmetric|3d",
       "2-D planar cross-section, 2-D axisymmetric (x = r >= 0, normal impact only) or 3-D."},
      {"case.spacing", Kind::length, "quantity", "", "> 0", "Initial particle spacing."},
      {"case.end_time", Kind::time, "quantity", "", "> 0", "Simulated time at which a run stops."},
      {"case.lattice", none, "string", "square (2-D), cubic (3-D)",
       "square|hexagonal|cubic|close_packed",
       "Particle lattice: square or hexagonal in 2-D, cubic or close_packed in 3-D."},
      {"case.smoothing_length_factor", none, "number", "1.3", "[1.0, 2.5]",
       "Initial smoothing length over spacing (h = factor * spacing)."},
      {"case.symmetry", none, "string", "none", "none|half|quarter",
       "3-D normal impact only: model x >= 0 (half) or x, y >= 0 (quarter)."},
      {"case.min_particles_through_thickness", none, "integer", "2", "[2, 100]",
       "The layout fails when a layer has fewer particles through its thickness (warns below 4) "
       "or across its width (the radius in axisymmetric runs)."},
      {"case.max_particles", none, "integer", "10000000", "[1, 1000000000]",
       "The case is refused when its particle count, estimated from the geometry before any "
       "lattice is made, is larger: a guard against a spacing or size that would fill the memory "
       "(a 3-D solve takes about 6 kB per particle, so 10 million need some 60 GB). Raise it for "
       "a bigger run."},
  };
}

// [projectile]
std::vector<KeyDeclaration> projectile_keys() {
  return {
      {"projectile.material", none, "string", "", "",
       "Material name; materials/<name>.toml must exist."},
      {"projectile.shape", none, "string", "sphere", "sphere|cylinder|mesh",
       "Sphere, cylinder (axis along the velocity) or closed triangle mesh."},
      {"projectile.diameter", Kind::length, "quantity", "", "> 0",
       "Diameter; required for sphere and cylinder, not used for mesh."},
      {"projectile.length", Kind::length, "quantity", "", "> 0",
       "Cylinder length along its axis; required for and only used with shape = \"cylinder\"."},
      {"projectile.file", none, "string", "", "",
       "Closed triangle mesh (STL, OFF, OBJ or PLY), relative to the case file's folder (without "
       "'..') or "
       "absolute; required for and only used with shape = \"mesh\"."},
      {"projectile.scale", Kind::length, "quantity", "1 m", "> 0",
       "Length of one mesh-file unit (\"1 mm\" for a file in millimetres); mesh only."},
      {"projectile.velocity", Kind::velocity, "quantity", "", "> 0", "Impact speed."},
      {"projectile.angle", Kind::angle, "quantity", "0 deg", "[0 deg, 90 deg)",
       "Impact angle from the shield normal, tilted towards +x; 0 in axisymmetric runs and "
       "with symmetry planes."},
      {"projectile.standoff", Kind::length, "quantity", "case.spacing", ">= 0",
       "Gap from the projectile's leading point to the first layer's front face "
       "(default: one particle spacing)."},
  };
}

// [[layer]]
std::vector<KeyDeclaration> layer_keys() {
  return {
      {"layer[].name", none, "string", "", "",
       "Body name, unique; not \"projectile\". The last layer is the rear wall."},
      {"layer[].material", none, "string", "", "",
       "Material name; materials/<name>.toml must exist."},
      {"layer[].thickness", Kind::length, "quantity", "", "> 0",
       "Thickness along the stacking axis."},
      {"layer[].gap", Kind::length, "quantity", "0 mm", ">= 0",
       "Empty space from the previous layer's rear face; 0 for the first layer."},
      {"layer[].width", Kind::length, "quantity", "", "> 0",
       "Lateral extent (the diameter in axisymmetric and 3-D runs)."},
      {"layer[].layup_angle", Kind::angle, "quantity", "0 deg", "[-90 deg, 90 deg]",
       "Composite fibre direction from the lateral axis, in the layer's plane."},
  };
}

// [solver]
std::vector<KeyDeclaration> solver_keys() {
  return {
      {"solver.kernel", none, "string", "wendland_c2", "cubic_spline|wendland_c2", "SPH kernel."},
      {"solver.cfl", none, "number", "0.3", "(0, 1]", "Courant number of the time step."},
      {"solver.artificial_viscosity_alpha", none, "number", "1.0", ">= 0",
       "Monaghan artificial viscosity, linear term."},
      {"solver.artificial_viscosity_beta", none, "number", "2.0", ">= 0",
       "Monaghan artificial viscosity, quadratic term."},
      {"solver.artificial_stress", none, "bool", "true", "",
       "Gray-Monaghan-Swift (2001) artificial stress against the tensile instability."},
      {"solver.artificial_stress_epsilon", none, "number", "0.3", "[0, 1]",
       "Artificial stress strength."},
      {"solver.variable_smoothing_length", none, "bool", "true", "", "Evolve h with the density."},
      {"solver.neighbour_skin", none, "number", "0.2", "[0, 1]",
       "Neighbour-list skin as a fraction of the support radius."},
      {"solver.min_dt", Kind::time, "quantity", "1e-14 s", "> 0",
       "A time step below this stops the run as unstable."},
      {"solver.initial_temperature", Kind::temperature, "quantity", "293 K", "> 0",
       "Initial temperature of every body."},
      {"solver.heat_conduction", none, "number", "1", "[0, 1]",
       "Factor on every material's thermal conductivity, for the heat conducted between "
       "particles and its dissipation (seed eqs 6-8): 1 = the material files' values, 0 = no "
       "conduction (adiabatic), between = a conductivity scaled by it."},
      {"solver.material_model", none, "string", "auto", "auto|elastic_plastic|hydro",
       "auto: each material's own model; else every metal_damage material runs this simpler "
       "model."},
      {"solver.gradient_correction", none, "bool", "false", "",
       "Randles-Libersky normalisation of the velocity gradient (experimental)."},
      {"solver.force_correction", none, "bool", "false", "",
       "Momentum and energy sums as the exact partner of the corrected velocity gradient (bending "
       "of thin plates: removes a free-surface stiffness error; needs gradient_correction)."},
      {"solver.hourglass_stiffness", none, "number", "0", "[0, 10]",
       "Hourglass control against the initial configuration (Ganzenmueller 2015): stiffness of the "
       "pair springs on non-affine motion, in units of the shear modulus; 0 = off. For elastic "
       "structures with moderate deformation (oscillating plate); planar or 3-D without symmetry "
       "planes."},
      {"solver.stop_when_settled", none, "bool", "false", "",
       "End the run before case.end_time once the rear wall's verdict is settled: the rear wall "
       "is perforated, or the debris has reached it and it has come to rest "
       "(solver/verdict_monitor.hpp; summary.json's stop_reason says which). sphield-study, "
       "sphield-validate and sphield-run turn it on for their cases."},
      {"solver.shock_heating", none, "bool", "true", "",
       "The metals' temperature takes the artificial viscosity's heating (the shock's entropy; "
       "metal_damage model), so that strongly shocked debris melts. On by default together with "
       "solver.molten_spall: alone it made walls perforate that held in the tests; with it, 33 "
       "of 46 near-limit calibration shots are right against 32 with neither "
       "(docs/validation.md, \"Molten debris\")."},
      {"solver.molten_spall", none, "bool", "true", "",
       "Molten metal (temperature at or above the melting curve) carries at most a tenth of "
       "the metal's spall strength ([failure].tension_cutoff) as hydrostatic tension "
       "(metal_damage model; Kanel et al.: melting lowers the spall strength of a metal by at "
       "least an order of magnitude), so that molten debris breaks up instead of holding "
       "together. Needs solver.shock_heating for debris to melt "
       "(docs/validation.md, \"Molten debris\")."},
      {"solver.skip_resting_bodies", none, "bool", "true", "",
       "A body that starts at rest (no velocity, stress or rate, a uniform state: a shield "
       "layer before the debris comes) is left out of the pair passes until a particle of "
       "another body comes within its neighbour-list reach. Its rates are exactly zero "
       "meanwhile, so the results are the same bit for bit; false computes every body at "
       "every step (docs/architecture.md, \"Resting bodies\")."},
  };
}

// [output]
std::vector<KeyDeclaration> output_keys() {
  return {
      {"output.snapshot_every", Kind::time, "quantity", "1 us", "> 0",
       "Simulated time between snapshots."},
      {"output.vtk", none, "bool", "true", "", "Also write VTK (.vtu + .pvd) snapshots."},
      {"output.checkpoint_every", Kind::time, "quantity", "0 s", ">= 0",
       "Simulated time between checkpoints (0: at each snapshot)."},
  };
}

std::vector<KeyDeclaration> declare_case_keys() {
  std::vector<KeyDeclaration> keys;
  for (auto* part : {&section_keys, &case_section_keys, &projectile_keys, &layer_keys, &solver_keys,
                     &output_keys}) {
    for (auto& key : part()) keys.push_back(std::move(key));
  }
  return keys;
}

}  // namespace

const KeyTable& case_key_table() {
  static const KeyTable keys("case", declare_case_keys());
  return keys;
}

const std::vector<KeyDeclaration>& case_keys() { return case_key_table().keys(); }

}  // namespace sphield::core
