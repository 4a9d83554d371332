#pragma once
// Calibration of the composite damage model's "non-standard" constants (seed section 5: "obtained
// through comparison of dynamic tensile tests with numerical simulations of the same test").
//
// The test: a material point of the equivalent medium (local axes = laminate axes, 3-D mapping)
// under uniaxial stress at a constant strain rate along one axis (or engineering shear rate in
// one plane); the five other stress components are held at zero by Newton iteration on their
// strain rates every step; e follows the stress power, rho the continuity equation.
//
// Per mode (axis/plane and sign) the unknowns are the eq (15) threshold sigma_t (or sigma_c, S),
// the rate B and the diagonal Onsager coefficient A_kk; the targets at the reference strain rate:
//   (1) peak nominal stress = the strength X of that mode;
//   (2) damage at the peak = omega_peak (the secant modulus at the peak is (1 - omega_peak) E);
//   (3) failure (D^C = D*^C, eq 16) when the stress has fallen to `residual` x peak after the peak.
// Off-diagonal Onsager terms are zero (no data couples the modes). The tests fix only D*/A_kk;
// the scale D*^C is then chosen so that the damage-rate term of eq (14) is at most
// `eq14_limit` x X at failure in every mode (it is a correction, not a second strength).
// Without eq (14) the problem is closed form: with lambda = B sigma_t^2/(E eps_dot),
// omega_peak ~ 1/(2 lambda) and peak/sigma_t ~ 1 + 1/(2 lambda); the iteration starts there.
#include <string>
#include <vector>

#include "solver/materials/composite_damage.hpp"

namespace sphield::tools {

struct UniaxialTest {
  int component = 0;       // Voigt component in laminate axes (0..5)
  double sign = 1;         // +1 tension / positive shear, -1 compression
  double strain_rate = 0;  // 1/s (engineering for shear)
  double strain_step = 0;  // strain increment per step
  double max_strain = 0;   // stop after this strain
  bool stop_at_peak = false;
  double residual = 0.1;  // record the time the stress falls to residual x peak
};

struct UniaxialResult {
  double peak_stress = 0;  // |nominal| peak (Pa)
  double strain_at_peak = 0;
  double damage_at_peak = 0;
  double time_at_peak = 0;
  double residual_time = -1;           // s; -1 if not reached
  double dissipation_at_residual = 0;  // D^C (J/kg) at residual_time
  double failure_time = -1;            // s; -1 if the point did not fail
  double eq14_at_failure = 0;          // |eq (14) damage-rate stress| just before failure (Pa)
  std::vector<double> strain, stress, damage;  // history (|.| along the test axis)
};

/// Runs one uniaxial test on a copy of the model with the given (local = laminate) parameters.
[[nodiscard]] UniaxialResult run_uniaxial(const solver::CompositeDamageModel& model,
                                          const UniaxialTest& test);

struct Mode {
  std::string name;  // "1t", "1c", ..., "12"
  int component = 0;
  double sign = 1;
  double modulus = 0;       // uniaxial modulus of the equivalent medium along the test axis (Pa)
  double target = 0;        // strength X of the mode (Pa)
  std::string target_rule;  // how the target follows from the ply strengths
};

/// The nine modes and their targets for a laminate (fibre-failure strain rule in the plane).
[[nodiscard]] std::vector<Mode> laminate_modes(const solver::CompositeDamageParams& p);

struct CalibrationOptions {
  double strain_rate = 400;  // 1/s
  double peak_damage = 0.005;
  double residual = 0.1;
  double eq14_limit = 0.05;
  int steps_to_strength = 500;  // strain steps up to X/E
};

struct ModeResult {
  Mode mode;
  double threshold = 0, rate = 0, onsager = 0;              // sigma_t|c|S, B, A_kk (matrix entry)
  UniaxialResult at_reference;                              // with failure
  std::vector<std::pair<double, double>> rate_sensitivity;  // (strain rate, peak stress)
};

struct Calibration {
  double critical_dissipation = 0;  // D*^C (J/kg)
  std::vector<ModeResult> modes;
};

/// Fits all modes; returns the parameters and the reference-rate results.
[[nodiscard]] Calibration calibrate(const solver::CompositeDamageParams& base,
                                    const CalibrationOptions& opt);
/// The calibrated parameters written into a copy of base (laminate axes).
[[nodiscard]] solver::CompositeDamageParams apply(const solver::CompositeDamageParams& base,
                                                  const Calibration& c);

}  // namespace sphield::tools
