#pragma once
// Exact solution of the 1-D Riemann problem for an ideal gas (Toro, "Riemann Solvers and
// Numerical Methods for Fluid Dynamics", 3rd ed., ch. 4): the Sod shock tube and its relatives.
// Used by the verification tests and available to reports. Units arbitrary but consistent.
#include <cmath>
#include <stdexcept>

namespace sphield::solver::analytic {

struct GasState {
  double density, velocity, pressure;
};

class RiemannSolution {
 public:
  RiemannSolution(GasState left, GasState right, double gamma) : l_(left), r_(right), g_(gamma) {
    cl_ = std::sqrt(g_ * l_.pressure / l_.density);
    cr_ = std::sqrt(g_ * r_.pressure / r_.density);
    // Newton iteration on f(p) = f_L(p) + f_R(p) + (u_R - u_L) = 0 (Toro eq 4.5).
    double p = 0.5 * (l_.pressure + r_.pressure);
    for (int it = 0; it < 100; ++it) {
      double fl, dfl, fr, dfr;
      side(p, l_, cl_, fl, dfl);
      side(p, r_, cr_, fr, dfr);
      const double f = fl + fr + r_.velocity - l_.velocity;
      const double dp = -f / (dfl + dfr);
      p = std::max(1e-12, p + dp);
      if (std::abs(dp) < 1e-14 * p) break;
    }
    p_star_ = p;
    double fl, dfl, fr, dfr;
    side(p, l_, cl_, fl, dfl);
    side(p, r_, cr_, fr, dfr);
    u_star_ = 0.5 * (l_.velocity + r_.velocity) + 0.5 * (fr - fl);
  }

  [[nodiscard]] double pressure_star() const { return p_star_; }
  [[nodiscard]] double velocity_star() const { return u_star_; }
  /// Right-moving shock speed (when the right wave is a shock).
  [[nodiscard]] double right_shock_speed() const {
    const double q = p_star_ / r_.pressure;
    return r_.velocity + cr_ * std::sqrt((g_ + 1) / (2 * g_) * q + (g_ - 1) / (2 * g_));
  }

  /// State at similarity coordinate xi = (x - x0) / t.
  [[nodiscard]] GasState sample(double xi) const {
    const double g = g_;
    if (xi <= u_star_) {            // left of the contact
      if (p_star_ > l_.pressure) {  // left shock
        const double q = p_star_ / l_.pressure;
        const double s = l_.velocity - cl_ * std::sqrt((g + 1) / (2 * g) * q + (g - 1) / (2 * g));
        if (xi < s) return l_;
        return {l_.density * (q + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * q + 1), u_star_,
                p_star_};
      }
      const double c_star = cl_ * std::pow(p_star_ / l_.pressure, (g - 1) / (2 * g));
      const double head = l_.velocity - cl_, tail = u_star_ - c_star;
      if (xi < head) return l_;
      if (xi > tail) return {l_.density * std::pow(p_star_ / l_.pressure, 1 / g), u_star_, p_star_};
      const double u = 2 / (g + 1) * (cl_ + (g - 1) / 2 * l_.velocity + xi);
      const double c = 2 / (g + 1) * (cl_ + (g - 1) / 2 * (l_.velocity - xi));
      const double rho = l_.density * std::pow(c / cl_, 2 / (g - 1));
      return {rho, u, l_.pressure * std::pow(c / cl_, 2 * g / (g - 1))};
    }
    if (p_star_ > r_.pressure) {  // right shock
      const double q = p_star_ / r_.pressure;
      if (xi > right_shock_speed()) return r_;
      return {r_.density * (q + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * q + 1), u_star_, p_star_};
    }
    const double c_star = cr_ * std::pow(p_star_ / r_.pressure, (g - 1) / (2 * g));
    const double head = r_.velocity + cr_, tail = u_star_ + c_star;
    if (xi > head) return r_;
    if (xi < tail) return {r_.density * std::pow(p_star_ / r_.pressure, 1 / g), u_star_, p_star_};
    const double u = 2 / (g + 1) * (-cr_ + (g - 1) / 2 * r_.velocity + xi);
    const double c = 2 / (g + 1) * (cr_ - (g - 1) / 2 * (r_.velocity - xi));
    const double rho = r_.density * std::pow(c / cr_, 2 / (g - 1));
    return {rho, u, r_.pressure * std::pow(c / cr_, 2 * g / (g - 1))};
  }

 private:
  void side(double p, const GasState& s, double c, double& f, double& df) const {
    const double g = g_;
    if (p > s.pressure) {
      const double a = 2 / ((g + 1) * s.density), b = (g - 1) / (g + 1) * s.pressure;
      const double sq = std::sqrt(a / (p + b));
      f = (p - s.pressure) * sq;
      df = sq * (1 - 0.5 * (p - s.pressure) / (p + b));
    } else {
      f = 2 * c / (g - 1) * (std::pow(p / s.pressure, (g - 1) / (2 * g)) - 1);
      df = 1 / (s.density * c) * std::pow(p / s.pressure, -(g + 1) / (2 * g));
    }
  }

  GasState l_, r_;
  double g_, cl_ = 0, cr_ = 0, p_star_ = 0, u_star_ = 0;
};

}  // namespace sphield::solver::analytic
