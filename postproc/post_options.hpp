#pragma once
// The post-processor's three thresholds, with their defaults and the reasons for them.
// sphield-post exposes each as a command-line option (--damage-threshold, --link-factor,
// --velocity-threshold); post.json records the values used under "thresholds".
namespace sphield::postproc {

struct PostOptions {
  /// A particle counts as *broken* when its failed flag is set (the limiting specific dissipation
  /// criterion, seed eq. 8) or when its damage — the largest of volume_damage ω, shear_damage α
  /// and the composite damage components |ω_x|, |ω_y|, |ω_xy| present in the file — is at least
  /// this value. Broken particles never link into fragments and never block a hole.
  /// Range (0, 1]. Default 0.9: the models degrade stiffness and strength by (1 - ω) (eq. 5), so
  /// a particle at ω = 0.9 carries a tenth of its load and is, for a shield engineer, a crack.
  double damage_threshold = 0.9;

  /// Link distance factor F: two unbroken particles i, j are linked (same fragment) when
  /// |x_i - x_j| < F (h_i + h_j) / 2. Range > 0. Default 1.2: with the layout's h = 1.3 s this
  /// is 1.56 s, which links first and diagonal lattice neighbours (s and 1.41 s on a square
  /// lattice, s on hexagonal and close-packed ones, 1.41 s face diagonals on a cubic one) with
  /// room for 10 % stretching, but not two particles on either side of one broken particle (2 s).
  /// Full kernel support (F = 2, i.e. 2h = 2.6 s) would bridge such one-particle cracks.
  double link_factor = 1.2;

  /// A detached rear-wall fragment counts as spall only if its centre-of-mass axial velocity
  /// exceeds this value (m/s). Range >= 0. Default 10 m/s: it must be moving away, not resting on
  /// the wall; a fragment counts only once it has separated from the wall (no link left), so the
  /// threshold only has to reject fragments that will never leave.
  double velocity_threshold_m_s = 10.0;
};

/// Throws core::InputError naming the option and its value when out of range.
void check_options(const PostOptions& options);

}  // namespace sphield::postproc
