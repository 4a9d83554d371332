#pragma once
// Mie-Grueneisen equation of state with a linear Us-up Hugoniot reference (seed section 2;
// the standard hydrocode form, e.g. Steinberg UCRL-MA-106439, Autodyn theory manual):
//   mu = rho/rho0 - 1
//   compression (mu > 0): p = p_H(mu) (1 - Gamma0 mu / (2 (1 + mu))) + Gamma0 rho0 e,
//                         i.e. p = p_H + Gamma0 rho0 (e - e_H) with e_H = p_H mu / (2 rho0 (1+mu)),
//                         p_H = rho0 c0^2 mu (1 + mu) / [1 - (s - 1) mu]^2
//   expansion   (mu <= 0): p = rho0 c0^2 mu + Gamma0 rho e
// Compression uses Gamma rho = Gamma0 rho0 (the Hugoniot fit's assumption). In expansion the
// Grueneisen parameter is held at Gamma0 instead (Gamma rho = Gamma0 rho, continuous at rho0):
// with Gamma rho0 / rho growing without bound as rho -> 0, hot expanded debris (rho << rho0) was
// a thermal-pressure runaway - re-compressing it multiplies e by exp(Gamma0 rho0 / rho * ...),
// which blew up Whipple runs where the debris cloud hits the rear wall. A constant Gamma in
// expansion is the gas-like limit (p = Gamma0 rho e, an ideal gas of gamma = Gamma0 + 1) that
// expanded-state EOS branches (e.g. Tillotson's) reduce to.
// Sound speed from c^2 = dp/drho|_e + (p / rho^2) dp/de|_rho.
// Units: rho (kg/m^3), e (J/kg), p (Pa), c (m/s).
#include <algorithm>
#include <cmath>

namespace sphield::solver {

struct MieGruneisen {
  double reference_density = 0;  // rho0 (kg/m^3)
  double sound_speed = 0;        // c0 (m/s), bulk sound speed: Us intercept
  double hugoniot_slope = 0;     // s (-)
  double gruneisen = 0;          // Gamma0 (-)

  struct State {
    double pressure;     // Pa
    double sound_speed;  // m/s
  };

  /// Largest compression the linear Hugoniot allows (its denominator vanishes at 1/(s-1)).
  [[nodiscard]] double max_compression() const {
    return hugoniot_slope > 1.0 ? 0.95 / (hugoniot_slope - 1.0) : 1e30;
  }

  [[nodiscard]] State evaluate(double rho, double e) const {
    const double rho0 = reference_density;
    const double k = rho0 * sound_speed * sound_speed;
    const double mu = std::min(rho / rho0 - 1.0, max_compression());
    double p = 0, dp_dmu = 0, dp_de = gruneisen * rho0;
    if (mu > 0) {
      const double den = 1.0 - (hugoniot_slope - 1.0) * mu;
      const double f = mu * (1.0 + mu), g = den * den;
      const double ph = k * f / g;
      const double dph =
          k * ((1.0 + 2.0 * mu) * g + f * 2.0 * (hugoniot_slope - 1.0) * den) / (g * g);
      // p = p_H + Gamma0 rho0 (e - e_H), e_H = p_H mu / (2 rho0 (1 + mu)) on the Hugoniot.
      const double gfac = 1.0 - 0.5 * gruneisen * mu / (1.0 + mu);
      p = ph * gfac + gruneisen * rho0 * e;
      dp_dmu = dph * gfac - ph * 0.5 * gruneisen / ((1.0 + mu) * (1.0 + mu));
    } else {
      p = k * mu + gruneisen * rho * e;
      dp_dmu = k + gruneisen * rho0 * e;  // d/dmu at fixed e, rho = rho0 (1 + mu)
      dp_de = gruneisen * rho;
    }
    const double dp_drho = dp_dmu / rho0;
    double c2 = dp_drho + p / (rho * rho) * dp_de;
    c2 = std::max(c2, 0.01 * sound_speed * sound_speed);  // floor: expanded/hot states
    return {p, std::sqrt(c2)};
  }

  /// Hugoniot state behind a shock of particle velocity up: (Us, p) = (c0 + s up, rho0 Us up).
  [[nodiscard]] double hugoniot_shock_speed(double up) const {
    return sound_speed + hugoniot_slope * up;
  }
  [[nodiscard]] double hugoniot_pressure(double up) const {
    return reference_density * hugoniot_shock_speed(up) * up;
  }
};

}  // namespace sphield::solver
