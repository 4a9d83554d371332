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

namespace {

// The 1-D Lagrangian model of simulate_flyer_plate: the nodes and cells of both plates.
// Nodes: flyer 0..nf, target nf+1..nf+1+nt (nf and nf+1 are the contact pair). Cells: flyer
// k < nf between nodes k, k+1; target k = nf..nf+nt-1 between nodes k+1, k+2.
class FlyerPlate {
 public:
  explicit FlyerPlate(const FlyerPlateSetup& s);
  FlyerPlateResult run();

 private:
  [[nodiscard]] std::size_t left_node(std::size_t k) const { return k < nf_ ? k : k + 1; }
  [[nodiscard]] double energy() const;
  [[nodiscard]] double stable_time_step() const;
  void drift(double dt);
  double update_cells(double dt);  // returns the largest tension
  void accelerate();
  void record(FlyerPlateResult& r) const;
  void summarise(FlyerPlateResult& r) const;

  const FlyerPlateSetup& s_;
  MetalDamageModel model_;
  double rho0_, c0_;
  std::size_t nf_, nt_;
  double dxt_;
  std::size_t N_, C_;
  std::vector<double> x_, u_, a_, mnode_;
  std::vector<double> mcell_, sxx_, q_, e_, cs_, heat_, opening_work_;
  std::vector<MaterialPoint> mp_;
  std::size_t cf_, ct_, fs_, gauge_;  // contact nodes, target free surface, mid-plane cell
  bool in_contact_ = true;
};

FlyerPlate::FlyerPlate(const FlyerPlateSetup& s)
    : s_(s),
      model_(s.material),
      rho0_(s.material.eos.reference_density),
      c0_(s.material.eos.sound_speed) {
  const int nf = std::max(4, static_cast<int>(std::lround(s.flyer_thickness / s.cell_size)));
  const int nt = std::max(4, static_cast<int>(std::lround(s.target_thickness / s.cell_size)));
  nf_ = static_cast<std::size_t>(nf);
  nt_ = static_cast<std::size_t>(nt);
  const double dxf = s.flyer_thickness / nf;
  dxt_ = s.target_thickness / nt;
  N_ = nf_ + nt_ + 2;
  C_ = nf_ + nt_;
  x_.assign(N_, 0.0);
  u_.assign(N_, 0.0);
  a_.assign(N_, 0.0);
  mnode_.assign(N_, 0.0);
  mcell_.assign(C_, 0.0);
  sxx_.assign(C_, 0.0);
  q_.assign(C_, 0.0);
  e_.assign(C_, 0.0);
  cs_.assign(C_, c0_);
  heat_.assign(C_, 0.0);
  opening_work_.assign(C_, 0.0);
  mp_.assign(C_, MaterialPoint{});
  for (int j = 0; j <= nf; ++j) {
    x_[static_cast<std::size_t>(j)] = -s.flyer_thickness + j * dxf;
    u_[static_cast<std::size_t>(j)] = s.impact_velocity;
  }
  for (int j = 0; j <= nt; ++j) x_[static_cast<std::size_t>(nf + 1 + j)] = j * dxt_;
  for (std::size_t k = 0; k < C_; ++k) {
    const auto l = left_node(k);
    mcell_[k] = rho0_ * (x_[l + 1] - x_[l]);
    mnode_[l] += 0.5 * mcell_[k];
    mnode_[l + 1] += 0.5 * mcell_[k];
    mp_[k].density = rho0_;
  }
  cf_ = nf_;
  ct_ = cf_ + 1;
  fs_ = N_ - 1;
  gauge_ = cf_ + nt_ / 2;
  // The impact: the two contact nodes stick (momentum conserving).
  const double uc = (mnode_[cf_] * u_[cf_] + mnode_[ct_] * u_[ct_]) / (mnode_[cf_] + mnode_[ct_]);
  u_[cf_] = u_[ct_] = uc;
}

double FlyerPlate::energy() const {
  double total = 0;
  for (std::size_t j = 0; j < N_; ++j) total += 0.5 * mnode_[j] * u_[j] * u_[j];
  for (std::size_t k = 0; k < C_; ++k) total += mcell_[k] * e_[k];
  return total;
}

double FlyerPlate::stable_time_step() const {
  double dt = 1e300;
  for (std::size_t k = 0; k < C_; ++k) {
    const auto l = left_node(k);
    const double dx = x_[l + 1] - x_[l];
    dt = std::min(dt, s_.cfl * dx / (cs_[k] + std::abs(u_[l + 1] - u_[l])));
  }
  if (!(dt > 1e-15)) throw std::runtime_error("flyer_plate: time step collapsed");
  return dt;
}

void FlyerPlate::drift(double dt) {
  for (std::size_t j = 0; j < N_; ++j) x_[j] += dt * u_[j];
  if (!in_contact_ && x_[cf_] >= x_[ct_]) {  // re-impact at the interface
    const double uc = (mnode_[cf_] * u_[cf_] + mnode_[ct_] * u_[ct_]) / (mnode_[cf_] + mnode_[ct_]);
    u_[cf_] = u_[ct_] = uc;
    x_[cf_] = x_[ct_] = 0.5 * (x_[cf_] + x_[ct_]);
    in_contact_ = true;
  }
}

// Cells: rate of deformation, energy, the material model, artificial viscosity.
double FlyerPlate::update_cells(double dt) {
  double tension = 0;
  for (std::size_t k = 0; k < C_; ++k) {
    const auto l = left_node(k);
    const double dx = x_[l + 1] - x_[l];
    if (!(dx > 0)) throw std::runtime_error("flyer_plate: tangled cell");
    const double du = u_[l + 1] - u_[l];
    const double rho = mcell_[k] / dx;
    const double dxx = du / dx;
    const double sig_old = sxx_[k] - mp_[k].pressure - q_[k];
    e_[k] += dt * sig_old * dxx / rho;
    StepInput in;
    in.velocity_gradient = Mat3::Zero();
    in.velocity_gradient(0, 0) = dxx;
    in.dt = dt;
    in.density = rho;
    in.specific_internal_energy = e_[k];
    const double omega_old = mp_[k].volume_damage;
    Dissipation d;
    cs_[k] = model_.update(in, mp_[k], &d);
    sxx_[k] = mp_[k].deviatoric_stress(0, 0);
    heat_[k] += d.fracture * dt;
    opening_work_[k] +=
        std::max(0.0, -mp_[k].pressure) * std::max(0.0, mp_[k].volume_damage - omega_old);
    q_[k] = du < 0 ? rho * (s_.q_quadratic * du * du + s_.q_linear * cs_[k] * (-du)) : 0.0;
    tension = std::max(tension, -mp_[k].pressure);
  }
  return tension;
}

// Accelerations from the cell stresses (sigma_xx - q) and the no-tension contact.
void FlyerPlate::accelerate() {
  std::fill(a_.begin(), a_.end(), 0.0);
  for (std::size_t k = 0; k < C_; ++k) {
    const auto l = left_node(k);
    const double sig = sxx_[k] - mp_[k].pressure - q_[k];
    a_[l] += sig;  // a tensile cell pulls its nodes together
    a_[l + 1] -= sig;
  }
  const double sf = a_[cf_], st = a_[ct_];  // net force on each side from its own cells
  if (in_contact_) {
    // The compressive contact force F that makes both sides move together:
    // (sf - F)/m_f = (st + F)/m_t. F < 0 would be tension: the interface opens instead.
    const double joint = (sf + st) / (mnode_[cf_] + mnode_[ct_]);
    const double contact = (mnode_[ct_] * sf - mnode_[cf_] * st) / (mnode_[cf_] + mnode_[ct_]);
    if (contact < 0) {
      in_contact_ = false;
    } else {
      a_[cf_] = joint * mnode_[cf_];
      a_[ct_] = joint * mnode_[ct_];
    }
  }
  for (std::size_t j = 0; j < N_; ++j) a_[j] /= mnode_[j];
}

void FlyerPlate::record(FlyerPlateResult& r) const {
  r.peak_pressure = std::max(r.peak_pressure, mp_[gauge_].pressure);
  r.peak_stress = std::max(r.peak_stress, mp_[gauge_].pressure - sxx_[gauge_]);
}

// Damage state: the spall plane is the most damaged target cell.
void FlyerPlate::summarise(FlyerPlateResult& r) const {
  std::size_t spall = cf_;
  for (std::size_t k = cf_; k < C_; ++k) {
    if (mp_[k].volume_damage > mp_[spall].volume_damage) spall = k;
  }
  r.max_volume_damage = mp_[spall].volume_damage;
  r.spall_plane = (static_cast<double>(spall - cf_) + 0.5) * dxt_;
  r.spall_plane_dissipation = mp_[spall].specific_dissipation;
  r.fracture_heat_ratio = opening_work_[spall] > 0 ? heat_[spall] / opening_work_[spall] : 0.0;
  for (std::size_t k = 0; k < C_; ++k) {
    if (mp_[k].failed) ++r.failed_cells;
    const double xc = k < cf_ ? -1.0 : (static_cast<double>(k - cf_) + 0.5) * dxt_;
    if (k < cf_ || std::abs(xc - r.spall_plane) > 0.5e-3) {
      r.bulk_dissipation = std::max(r.bulk_dissipation, mp_[k].specific_dissipation);
    }
  }
}

FlyerPlateResult FlyerPlate::run() {
  const double end_time =
      s_.end_time > 0 ? s_.end_time
                      : 1.6 * (2.0 * s_.flyer_thickness + s_.target_thickness) / c0_ + 1.0e-6;
  const double e0 = energy();
  FlyerPlateResult r;
  const double sample = 2e-9;
  double t = 0, next_sample = 0;
  while (t < end_time) {
    const double dt = stable_time_step();
    drift(dt);
    r.max_tension = std::max(r.max_tension, update_cells(dt));
    record(r);
    // kick (velocity Verlet collapsed to leapfrog: u^{n+1/2} = u^{n-1/2} + dt a^n)
    accelerate();
    for (std::size_t j = 0; j < N_; ++j) u_[j] += dt * a_[j];
    t += dt;
    while (t >= next_sample) {
      r.time.push_back(next_sample);
      r.free_surface_velocity.push_back(u_[fs_]);
      r.gauge_pressure.push_back(mp_[gauge_].pressure);
      r.gauge_stress.push_back(mp_[gauge_].pressure - sxx_[gauge_]);
      next_sample += sample;
    }
  }
  analyse_pullback(r.time, r.free_surface_velocity, rho0_, c0_, r);
  summarise(r);
  r.energy_error = (energy() - e0) / e0;
  return r;
}

}  // namespace

FlyerPlateResult simulate_flyer_plate(const FlyerPlateSetup& s) { return FlyerPlate(s).run(); }

}  // namespace sphield::calibration
