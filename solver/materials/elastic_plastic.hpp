#pragma once
// Elastic-perfectly-plastic solid with a Mie-Grueneisen EOS (the strength model without damage):
//   hypoelastic deviatoric stress with the Jaumann rate  dS/dt = 2 G D' + W S - S W,
//   J2 plasticity by radial return to the von Mises surface sqrt(3/2 S:S) = Y,
//   a tension cutoff: when p < -p_cut the particle fails (no tension, no shear afterwards).
// Units SI. G shear modulus, Y yield stress, p_cut hydrostatic tension limit (spall strength).
#include <algorithm>
#include <cmath>
#include <optional>

#include "solver/materials/material_point.hpp"
#include "solver/materials/mie_gruneisen.hpp"

namespace sphield::solver {

/// Ideal gas p = (gamma - 1) rho e, c = sqrt(gamma p / rho): for the gas-dynamics verification
/// problems (Sod, Noh), selected with [eos] type = "ideal_gas" and model = "hydro".
struct IdealGas {
  double gamma = 1.4;
  [[nodiscard]] MieGruneisen::State evaluate(double rho, double e) const {
    const double p = (gamma - 1.0) * rho * e;
    return {p, std::sqrt(std::max(gamma * p / rho, 1e-300))};
  }
};

struct ElasticPlasticParams {
  MieGruneisen eos;
  std::optional<IdealGas> ideal_gas;  // replaces eos when set
  double shear_modulus = 0;           // G (Pa); 0 = fluid
  double yield_stress = 0;            // Y (Pa)
  double tension_cutoff = 0;          // p_cut (Pa, > 0); 0 = no tension limit
};

class ElasticPlasticModel {
 public:
  explicit ElasticPlasticModel(ElasticPlasticParams p) : params_(p) {}
  /// Advances S, p, plastic strain and the failed flag over in.dt; returns the longitudinal
  /// sound speed sqrt(c_eos^2 + 4G/(3 rho)) used by the CFL condition.
  double update(const StepInput& in, MaterialPoint& mp, Dissipation* dissipation = nullptr) const;
  [[nodiscard]] const ElasticPlasticParams& params() const { return params_; }
  [[nodiscard]] double reference_density() const { return params_.eos.reference_density; }
  [[nodiscard]] double thermal_conductivity() const { return 0.0; }
  [[nodiscard]] double specific_heat() const { return 0.0; }

 private:
  ElasticPlasticParams params_;
};

/// Jaumann update of a deviatoric stress: S + dt (2 G D' + W S - S W), for all models.
[[nodiscard]] Mat3 jaumann_elastic_trial(const Mat3& S, const Mat3& L, double shear_modulus,
                                         double dt);
/// Radial return of the symmetric S onto sqrt(3/2 S:S) <= Y; returns the equivalent plastic
/// strain increment.
double radial_return(Mat3& S, double yield_stress, double shear_modulus);

}  // namespace sphield::solver
