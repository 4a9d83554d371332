// The elastic-perfectly-plastic model: Jaumann rate, radial return, tension cutoff.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "solver/detail/positive_part.hpp"
#include "solver/materials/elastic_plastic.hpp"

using namespace sphield::solver;

namespace {
ElasticPlasticParams params() {
  ElasticPlasticParams p;
  p.eos = {2703.0, 5240.0, 1.40, 1.97};
  p.shear_modulus = 27.6e9;
  p.yield_stress = 0.29e9;
  p.tension_cutoff = 1.0e9;
  return p;
}
}  // namespace

TEST_CASE("pure shear stays elastic below yield with S = 2 G eps", "[unit][strength]") {
  const ElasticPlasticModel model(params());
  MaterialPoint mp;
  mp.density = 2703;
  StepInput in;
  in.velocity_gradient.setZero();
  in.velocity_gradient(0, 1) = 1e3;  // simple shear rate 1e3 /s: D_xy = 500 /s
  in.velocity_gradient(1, 0) = 1e3;  // symmetric: pure shear (no spin)
  in.dt = 1e-9;
  in.density = 2703;
  for (int k = 0; k < 1000; ++k) model.update(in, mp);
  // Total shear strain eps_xy = D_xy t = 1e3 * 1e-6 = 1e-3 -> S_xy = 2 G eps = 55.2 MPa <
  // Y/sqrt(3).
  CHECK(mp.deviatoric_stress(0, 1) == Approx(2 * 27.6e9 * 1e-3).epsilon(1e-9));
  CHECK(mp.plastic_strain == 0.0);
}

TEST_CASE("radial return keeps the von Mises stress at the yield stress", "[unit][strength]") {
  const ElasticPlasticModel model(params());
  MaterialPoint mp;
  mp.density = 2703;
  StepInput in;
  in.velocity_gradient.setZero();
  in.velocity_gradient(0, 0) = 1e5;
  in.velocity_gradient(1, 1) = -1e5;  // isochoric stretch
  in.dt = 1e-9;
  in.density = 2703;
  for (int k = 0; k < 2000; ++k) model.update(in, mp);
  const double vm = std::sqrt(1.5 * mp.deviatoric_stress.cwiseProduct(mp.deviatoric_stress).sum());
  CHECK(vm == Approx(0.29e9).epsilon(1e-12));
  // Plastic strain = total equivalent strain - elastic part: eps_eq = 2/sqrt(3) * 1e5 * 2e-6.
  const double eps_eq = 2.0 / std::sqrt(3.0) * 1e5 * 2e-6;
  CHECK(mp.plastic_strain == Approx(eps_eq - 0.29e9 / (3 * 27.6e9)).epsilon(1e-6));
  CHECK(std::abs(mp.deviatoric_stress.trace()) < 1e-3);
}

TEST_CASE("Jaumann rate rotates stress without changing its invariants", "[unit][strength]") {
  Mat3 S = Mat3::Zero();
  S(0, 0) = 1e8;
  S(1, 1) = -1e8;
  Mat3 L = Mat3::Zero();
  L(0, 1) = 1e4;
  L(1, 0) = -1e4;  // rigid rotation, spin 1e4 rad/s
  const double norm0 = S.norm();
  for (int k = 0; k < 1000; ++k) S = jaumann_elastic_trial(S, L, 27.6e9, 1e-8);
  // Explicit Jaumann update grows the norm by (1 + (w dt)^2)^(n/2) ~ 1 + 5e-5 here.
  CHECK(S.norm() == Approx(norm0).epsilon(1e-4));
  // Rotated by 0.1 rad (tensor components rotate at twice the angle): S_xy = -1e8 sin(0.2).
  CHECK(S(0, 1) == Approx(-1e8 * std::sin(0.2)).epsilon(1e-3));
}

TEST_CASE("tension beyond the cutoff fails the particle: no tension, no shear afterwards",
          "[unit][strength]") {
  const ElasticPlasticModel model(params());
  MaterialPoint mp;
  StepInput in;
  in.dt = 1e-9;
  in.density = 2703 * (1 - 0.01);  // p = -K mu = -0.742 GPa: below the 1 GPa cutoff
  model.update(in, mp);
  CHECK_FALSE(mp.failed);
  CHECK(mp.pressure < 0);
  in.density = 2703 * (1 - 0.02);  // -1.48 GPa: fails
  model.update(in, mp);
  CHECK(mp.failed);
  CHECK(mp.pressure == 0.0);
  in.density = 2703 * 1.01;  // compression still carried
  model.update(in, mp);
  CHECK(mp.pressure > 0);
  CHECK(mp.deviatoric_stress.norm() == 0.0);
}

TEST_CASE("the component-wise Jaumann update equals the matrix form for a general L",
          "[unit][strength]") {
  // jaumann_elastic_trial works on the six components of S; the reference here is the textbook
  // matrix form S + dt (2 G D' + W S - S W), made deviatoric. Tolerance 1e-14 of |S|: round-off
  // of a few operations on numbers of the size of |S| and G |L| dt.
  const double G = 27.6e9, dt = 1e-8;
  Mat3 L;
  L << 1.3e4, -2.1e4, 0.7e4, 3.3e4, -0.4e4, 1.9e4, -2.6e4, 0.8e4, 2.2e4;
  Mat3 S;
  S << 1.1e8, 0.3e8, -0.6e8, 0.3e8, -0.4e8, 0.9e8, -0.6e8, 0.9e8, -0.7e8;
  const Mat3 D = 0.5 * (L + L.transpose()), W = 0.5 * (L - L.transpose());
  Mat3 expected = S + dt * (2.0 * G * (D - D.trace() / 3.0 * Mat3::Identity()) + W * S - S * W);
  expected -= expected.trace() / 3.0 * Mat3::Identity();
  const Mat3 got = jaumann_elastic_trial(S, L, G, dt);
  CHECK((got - expected).cwiseAbs().maxCoeff() < 1e-14 * S.norm());
  CHECK((got - got.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(std::abs(got.trace()) < 1e-14 * S.norm());
  // The radial return's equivalent stress is that of the full double contraction.
  Mat3 big = 10.0 * S;
  const double vm = std::sqrt(1.5 * big.cwiseProduct(big).sum());
  const double deps = radial_return(big, 0.29e9, G);
  CHECK(deps == Approx((vm - 0.29e9) / (3.0 * G)).epsilon(1e-13));
  CHECK(std::sqrt(1.5 * big.cwiseProduct(big).sum()) == Approx(0.29e9).epsilon(1e-13));
}

TEST_CASE("positive part of a symmetric tensor equals its spectral reference", "[unit][strength]") {
  // positive_part (the artificial stress's input) against an independent eigendecomposition
  // (Eigen's iterative solver): random tensors of all sign patterns, including the compressed
  // ones it decides without eigenvalues. Tolerance 1e-12 of |s|: round-off of a closed-form
  // (2-D) or direct (3-D) solver against an iterative one.
  auto reference = [](const Mat3& s, int dim) {
    Mat3 out = Mat3::Zero();
    if (dim == 2) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(s.topLeftCorner<2, 2>());
      for (int k = 0; k < 2; ++k)
        if (es.eigenvalues()(k) > 0)
          out.topLeftCorner<2, 2>() +=
              es.eigenvalues()(k) * es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
      return out;
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> es(s);
    for (int k = 0; k < 3; ++k)
      if (es.eigenvalues()(k) > 0)
        out +=
            es.eigenvalues()(k) * es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
    return out;
  };
  std::uint64_t state = 12345;
  auto uniform = [&] {  // deterministic LCG in [-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 52) - 1.0;
  };
  int compressed = 0, mixed = 0;
  for (int dim : {2, 3}) {
    for (int n = 0; n < 2000; ++n) {
      Mat3 s;
      const double shift = 2.0 * uniform();  // moves the spectrum: all-negative to all-positive
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) s(a, b) = s(b, a) = uniform() + (a == b ? shift : 0.0);
      s *= 1e6;
      const Mat3 got = positive_part(s, dim);
      const Mat3 want = reference(s, dim);
      REQUIRE((got - want).cwiseAbs().maxCoeff() <= 1e-12 * s.norm());
      Mat3 whole = s;  // what an all-positive spectrum gives back
      if (dim == 2) {
        whole.row(2).setZero();
        whole.col(2).setZero();
      }
      if (want.isZero(0.0))
        ++compressed;
      else if ((want - whole).cwiseAbs().maxCoeff() > 1e-9 * s.norm())
        ++mixed;
    }
  }
  // Both the shortcut and the eigenvalue path were exercised.
  CHECK(compressed > 200);
  CHECK(mixed > 200);
}
