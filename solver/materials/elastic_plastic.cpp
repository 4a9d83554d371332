#include "solver/materials/elastic_plastic.hpp"

#include <algorithm>
#include <cmath>

namespace sphield::solver {

Mat3 jaumann_elastic_trial(const Mat3& S, const Mat3& L, double shear_modulus, double dt) {
  // Written out on the six components of the symmetric S (every particle, every step): with
  // D = (L + L^T)/2, W = (L - L^T)/2 and S symmetric, W S - S W = W S + (W S)^T is symmetric,
  // so the update keeps S exactly symmetric; its trace is removed against round-off drift.
  const double w01 = 0.5 * (L(0, 1) - L(1, 0)), w02 = 0.5 * (L(0, 2) - L(2, 0)),
               w12 = 0.5 * (L(1, 2) - L(2, 1));
  const double s00 = S(0, 0), s11 = S(1, 1), s22 = S(2, 2), s01 = S(0, 1), s02 = S(0, 2),
               s12 = S(1, 2);
  // (W S)_ab = sum_k W_ak S_kb with W_10 = -w01, W_20 = -w02, W_21 = -w12.
  const double ws00 = w01 * s01 + w02 * s02, ws11 = -w01 * s01 + w12 * s12,
               ws22 = -w02 * s02 - w12 * s12;
  const double ws01 = w01 * s11 + w02 * s12, ws10 = -w01 * s00 + w12 * s02;
  const double ws02 = w01 * s12 + w02 * s22, ws20 = -w02 * s00 - w12 * s01;
  const double ws12 = -w01 * s02 + w12 * s22, ws21 = -w02 * s01 - w12 * s11;
  const double g2 = 2.0 * shear_modulus, tr = (L(0, 0) + L(1, 1) + L(2, 2)) / 3.0;
  double n00 = s00 + dt * (g2 * (L(0, 0) - tr) + 2.0 * ws00);
  double n11 = s11 + dt * (g2 * (L(1, 1) - tr) + 2.0 * ws11);
  double n22 = s22 + dt * (g2 * (L(2, 2) - tr) + 2.0 * ws22);
  const double n01 = s01 + dt * (g2 * 0.5 * (L(0, 1) + L(1, 0)) + ws01 + ws10);
  const double n02 = s02 + dt * (g2 * 0.5 * (L(0, 2) + L(2, 0)) + ws02 + ws20);
  const double n12 = s12 + dt * (g2 * 0.5 * (L(1, 2) + L(2, 1)) + ws12 + ws21);
  const double mean = (n00 + n11 + n22) / 3.0;
  n00 -= mean;
  n11 -= mean;
  n22 -= mean;
  Mat3 next;
  next << n00, n01, n02, n01, n11, n12, n02, n12, n22;
  return next;
}

double radial_return(Mat3& S, double yield_stress, double shear_modulus) {
  // von Mises equivalent stress sqrt(3/2 S:S) of the symmetric S.
  const double diag = S(0, 0) * S(0, 0) + S(1, 1) * S(1, 1) + S(2, 2) * S(2, 2);
  const double off = S(0, 1) * S(0, 1) + S(0, 2) * S(0, 2) + S(1, 2) * S(1, 2);
  const double j2 = std::sqrt(1.5 * (diag + 2.0 * off));
  if (j2 <= yield_stress || j2 == 0.0) return 0.0;
  const double scale = std::max(yield_stress, 0.0) / j2;
  S *= scale;
  return shear_modulus > 0 ? (j2 - yield_stress) / (3.0 * shear_modulus) : 0.0;
}

double ElasticPlasticModel::update(const StepInput& in, MaterialPoint& mp,
                                   Dissipation* dissipation) const {
  const auto& p = params_;
  mp.density = in.density;
  mp.specific_internal_energy = in.specific_internal_energy;
  const auto eos = p.ideal_gas ? p.ideal_gas->evaluate(in.density, in.specific_internal_energy)
                               : p.eos.evaluate(in.density, in.specific_internal_energy);
  mp.pressure = eos.pressure;

  if (mp.failed || p.shear_modulus <= 0) {
    mp.deviatoric_stress.setZero();
  } else {
    mp.deviatoric_stress =
        jaumann_elastic_trial(mp.deviatoric_stress, in.velocity_gradient, p.shear_modulus, in.dt);
    const double deps = radial_return(mp.deviatoric_stress, p.yield_stress, p.shear_modulus);
    mp.plastic_strain += deps;
    if (dissipation && in.dt > 0) dissipation->mechanical = p.yield_stress * deps / in.dt;
  }
  // Tension cutoff: hydrostatic tension beyond the spall strength fails the particle.
  if (p.tension_cutoff > 0 && mp.pressure < -p.tension_cutoff) mp.failed = true;
  if (mp.failed) {
    mp.deviatoric_stress.setZero();
    mp.pressure = std::max(mp.pressure, 0.0);
  }
  const double g = mp.failed ? 0.0 : p.shear_modulus;
  return std::sqrt(eos.sound_speed * eos.sound_speed +
                   4.0 * g / (3.0 * std::max(in.density, 1e-12)));
}

}  // namespace sphield::solver
