// 1-D flyer-plate spall test with the metal_damage model; see flyer_plate.hpp.
#include "tools/calibrate-spall/flyer_plate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sphield::calibration {
namespace {

using solver::Dissipation;
using solver::Mat3;
using solver::MaterialPoint;
using solver::MetalDamageModel;
using solver::StepInput;

// Moving average over an odd window (removes the grid-scale ringing of the free surface).
std::vector<double> smooth(const std::vector<double>& v, std::size_t half) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t lo = i > half ? i - half : 0, hi = std::min(v.size() - 1, i + half);
    double s = 0;
    for (std::size_t k = lo; k <= hi; ++k) s += v[k];
    out[i] = s / static_cast<double>(hi - lo + 1);
  }
  return out;
}

}  // namespace

void analyse_pullback(const std::vector<double>& t, const std::vector<double>& u, double rho0,
                      double c0, FlyerPlateResult& r) {
  if (u.size() < 10) return;
  const double dt = t[1] - t[0];
  const auto us = smooth(u, static_cast<std::size_t>(std::max(1.0, 5e-9 / dt)));
  const double top = *std::max_element(us.begin(), us.end());
  if (top <= 0) return;
  // The main peak: the running maximum until the velocity has fallen by 10 % of it.
  std::size_t i = 0;
  while (i < us.size() && us[i] < 0.9 * top) ++i;
  std::size_t imax = i;
  for (; i < us.size(); ++i) {
    if (us[i] > us[imax]) imax = i;
    if (us[i] < us[imax] - 0.1 * top) break;
  }
  // The pull-back minimum: the lowest velocity before the signal first stops falling, i.e. is
  // non-decreasing for 30 ns (the spall signal: a plateau or a re-acceleration). A release that
  // ends below 10 % of the peak is a full unloading without spall.
  const auto window = static_cast<std::size_t>(std::max(2.0, 30e-9 / dt));
  std::size_t imin = imax, rising = 0;
  bool found = false;
  for (std::size_t k = imax + 1; k < us.size(); ++k) {
    if (us[k] < us[imin]) imin = k;
    rising = (us[k] >= us[k - 1] && us[imax] - us[imin] > 0.05 * top) ? rising + 1 : 0;
    if (rising >= window) {
      found = us[imin] > 0.1 * us[imax];
      break;
    }
  }
  r.max_free_surface_velocity = us[imax];
  r.pullback_minimum = us[imin];
  if (!found) return;
  const double du = us[imax] - us[imin];
  r.spall_strength = 0.5 * rho0 * c0 * du;
  std::size_t a = imax, b = imax;
  while (a < imin && us[a] > us[imax] - 0.1 * du) ++a;
  b = a;
  while (b < imin && us[b] > us[imax] - 0.9 * du) ++b;
  if (b > a) r.strain_rate = 0.8 * du / (t[b] - t[a]) / (2.0 * c0);
}

FlyerPlateResult simulate_flyer_plate(const FlyerPlateSetup& s) {
  const auto& p = s.material;
  const MetalDamageModel model(p);
  const double rho0 = p.eos.reference_density, c0 = p.eos.sound_speed;
  const int nf = std::max(4, static_cast<int>(std::lround(s.flyer_thickness / s.cell_size)));
  const int nt = std::max(4, static_cast<int>(std::lround(s.target_thickness / s.cell_size)));
  const double dxf = s.flyer_thickness / nf, dxt = s.target_thickness / nt;
  // Nodes: flyer 0..nf, target nf+1..nf+1+nt (nf and nf+1 are the contact pair). Cells: flyer
  // k < nf between nodes k, k+1; target k = nf..nf+nt-1 between nodes k+1, k+2.
  const int nodes = nf + nt + 2, cells = nf + nt;
  const auto left_node = [&](int k) { return static_cast<std::size_t>(k < nf ? k : k + 1); };
  const auto N = static_cast<std::size_t>(nodes), C = static_cast<std::size_t>(cells);
  std::vector<double> x(N), u(N), a(N, 0.0), mnode(N, 0.0);
  std::vector<double> mcell(C), sxx(C, 0.0), q(C, 0.0), e(C, 0.0), cs(C, c0);
  std::vector<double> heat(C, 0.0), opening_work(C, 0.0);
  std::vector<MaterialPoint> mp(C);
  for (int j = 0; j <= nf; ++j) {
    x[static_cast<std::size_t>(j)] = -s.flyer_thickness + j * dxf;
    u[static_cast<std::size_t>(j)] = s.impact_velocity;
  }
  for (int j = 0; j <= nt; ++j) x[static_cast<std::size_t>(nf + 1 + j)] = j * dxt;
  for (std::size_t k = 0; k < C; ++k) {
    const auto l = left_node(static_cast<int>(k));
    mcell[k] = rho0 * (x[l + 1] - x[l]);
    mnode[l] += 0.5 * mcell[k];
    mnode[l + 1] += 0.5 * mcell[k];
    mp[k].density = rho0;
  }
  const std::size_t cf = static_cast<std::size_t>(nf), ct = cf + 1;  // contact nodes
  const std::size_t fs = N - 1;                                      // target free surface
  const std::size_t gauge = cf + static_cast<std::size_t>(nt / 2);   // target mid-plane cell
  bool in_contact = true;
  {  // the impact: the two contact nodes stick (momentum conserving)
    const double uc = (mnode[cf] * u[cf] + mnode[ct] * u[ct]) / (mnode[cf] + mnode[ct]);
    u[cf] = u[ct] = uc;
  }
  const double end_time = s.end_time > 0
                              ? s.end_time
                              : 1.6 * (2.0 * s.flyer_thickness + s.target_thickness) / c0 + 1.0e-6;
  const auto energy = [&] {
    double total = 0;
    for (std::size_t j = 0; j < N; ++j) total += 0.5 * mnode[j] * u[j] * u[j];
    for (std::size_t k = 0; k < C; ++k) total += mcell[k] * e[k];
    return total;
  };
  const double e0 = energy();
  FlyerPlateResult r;
  const double sample = 2e-9;
  double t = 0, next_sample = 0;
  // Accelerations from the cell stresses (sigma_xx - q) and the no-tension contact.
  const auto accelerate = [&] {
    std::fill(a.begin(), a.end(), 0.0);
    for (std::size_t k = 0; k < C; ++k) {
      const auto l = left_node(static_cast<int>(k));
      const double sig = sxx[k] - mp[k].pressure - q[k];
      a[l] += sig;  // a tensile cell pulls its nodes together
      a[l + 1] -= sig;
    }
    const double sf = a[cf], st = a[ct];  // net force on each side from its own cells
    if (in_contact) {
      // The compressive contact force F that makes both sides move together:
      // (sf - F)/m_f = (st + F)/m_t. F < 0 would be tension: the interface opens instead.
      const double joint = (sf + st) / (mnode[cf] + mnode[ct]);
      const double contact = (mnode[ct] * sf - mnode[cf] * st) / (mnode[cf] + mnode[ct]);
      if (contact < 0) {
        in_contact = false;
      } else {
        a[cf] = joint * mnode[cf];
        a[ct] = joint * mnode[ct];
      }
    }
    for (std::size_t j = 0; j < N; ++j) a[j] /= mnode[j];
  };
  while (t < end_time) {
    double dt = 1e300;
    for (std::size_t k = 0; k < C; ++k) {
      const auto l = left_node(static_cast<int>(k));
      const double dx = x[l + 1] - x[l];
      dt = std::min(dt, s.cfl * dx / (cs[k] + std::abs(u[l + 1] - u[l])));
    }
    if (!(dt > 1e-15)) throw std::runtime_error("flyer_plate: time step collapsed");
    // drift
    for (std::size_t j = 0; j < N; ++j) x[j] += dt * u[j];
    if (!in_contact && x[cf] >= x[ct]) {  // re-impact at the interface
      const double uc = (mnode[cf] * u[cf] + mnode[ct] * u[ct]) / (mnode[cf] + mnode[ct]);
      u[cf] = u[ct] = uc;
      x[cf] = x[ct] = 0.5 * (x[cf] + x[ct]);
      in_contact = true;
    }
    // cells: rate of deformation, energy, the material model, artificial viscosity
    double tension = 0;
    for (std::size_t k = 0; k < C; ++k) {
      const auto l = left_node(static_cast<int>(k));
      const double dx = x[l + 1] - x[l];
      if (!(dx > 0)) throw std::runtime_error("flyer_plate: tangled cell");
      const double du = u[l + 1] - u[l];
      const double rho = mcell[k] / dx;
      const double dxx = du / dx;
      const double sig_old = sxx[k] - mp[k].pressure - q[k];
      e[k] += dt * sig_old * dxx / rho;
      StepInput in;
      in.velocity_gradient = Mat3::Zero();
      in.velocity_gradient(0, 0) = dxx;
      in.dt = dt;
      in.density = rho;
      in.specific_internal_energy = e[k];
      const double omega_old = mp[k].volume_damage;
      Dissipation d;
      cs[k] = model.update(in, mp[k], &d);
      sxx[k] = mp[k].deviatoric_stress(0, 0);
      heat[k] += d.fracture * dt;
      opening_work[k] +=
          std::max(0.0, -mp[k].pressure) * std::max(0.0, mp[k].volume_damage - omega_old);
      q[k] = du < 0 ? rho * (s.q_quadratic * du * du + s.q_linear * cs[k] * (-du)) : 0.0;
      tension = std::max(tension, -mp[k].pressure);
    }
    r.max_tension = std::max(r.max_tension, tension);
    r.peak_pressure = std::max(r.peak_pressure, mp[gauge].pressure);
    r.peak_stress = std::max(r.peak_stress, mp[gauge].pressure - sxx[gauge]);
    // kick (velocity Verlet collapsed to leapfrog: u^{n+1/2} = u^{n-1/2} + dt a^n)
    accelerate();
    for (std::size_t j = 0; j < N; ++j) u[j] += dt * a[j];
    t += dt;
    while (t >= next_sample) {
      r.time.push_back(next_sample);
      r.free_surface_velocity.push_back(u[fs]);
      r.gauge_pressure.push_back(mp[gauge].pressure);
      r.gauge_stress.push_back(mp[gauge].pressure - sxx[gauge]);
      next_sample += sample;
    }
  }
  analyse_pullback(r.time, r.free_surface_velocity, rho0, c0, r);
  // Damage state: the spall plane is the most damaged target cell.
  std::size_t spall = cf;
  for (std::size_t k = cf; k < C; ++k)
    if (mp[k].volume_damage > mp[spall].volume_damage) spall = k;
  r.max_volume_damage = mp[spall].volume_damage;
  r.spall_plane = (static_cast<double>(spall - cf) + 0.5) * dxt;
  r.spall_plane_dissipation = mp[spall].specific_dissipation;
  r.fracture_heat_ratio = opening_work[spall] > 0 ? heat[spall] / opening_work[spall] : 0.0;
  for (std::size_t k = 0; k < C; ++k) {
    if (mp[k].failed) ++r.failed_cells;
    const double xc = k < cf ? -1.0 : (static_cast<double>(k - cf) + 0.5) * dxt;
    if (k < cf || std::abs(xc - r.spall_plane) > 0.5e-3)
      r.bulk_dissipation = std::max(r.bulk_dissipation, mp[k].specific_dissipation);
  }
  r.energy_error = (energy() - e0) / e0;
  return r;
}

}  // namespace sphield::calibration
