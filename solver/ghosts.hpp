#pragma once
// Ghost particles: images of real particles across the boundaries that make them, so that every
// pair sum near a boundary is a full one. Three kinds of boundary:
//   - the axis r = 0 of an axisymmetric run and a 3-D model's symmetry plane x = 0 (mirror x),
//   - a 3-D quarter model's second symmetry plane y = 0 (mirror y),
//   - a periodic direction x in [lo, hi) (planar verification problems such as Sod's tube).
// A real particle within the neighbour-list radius of a boundary gets one ghost per image; the
// ghosts take the indices after the real particles (n, n + 1, ...) in every ghosted particle
// field (solver/particle_fields.hpp says which fields, when they are copied and how a mirror
// transforms them). Ghosts are made again at each neighbour rebuild.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sphield::solver {

/// What a ghost is the image of. A mirror negates the mirrored coordinate (and the mirrored
/// components of every vector and tensor); a periodic image is shifted by one period.
enum class GhostImage : std::uint8_t {
  mirror_x,       ///< across x = 0 (the axis, or a symmetry plane): x -> -x
  mirror_y,       ///< across y = 0 (a quarter model's second symmetry plane): y -> -y
  mirror_xy,      ///< across both planes (the corner image of a quarter model): x, y -> -x, -y
  periodic_low,   ///< of a particle near the low end, seen beyond the high end: x -> x + period
  periodic_high,  ///< of a particle near the high end, seen before the low end: x -> x - period
};

/// The map from a source particle to its image: x -> sign_x x + shift_x, y -> sign_y y, z -> z.
struct GhostMap {
  double sign_x = 1, sign_y = 1, shift_x = 0;
};

/// The boundaries of a run and the ghosts they make for the current neighbour list.
class Ghosts {
 public:
  /// Mirror planes: x = 0 (the axis of an axisymmetric run, or a 3-D symmetry plane) and y = 0.
  void set_mirrors(bool x, bool y) {
    mirror_x_ = x;
    mirror_y_ = y;
  }
  /// Periodic along x in [lo, hi) (planar runs).
  void set_periodic_x(double lo, double hi) {
    periodic_x_ = true;
    periodic_lo_ = lo;
    periodic_hi_ = hi;
  }
  [[nodiscard]] bool mirror_x() const { return mirror_x_; }
  [[nodiscard]] bool mirror_y() const { return mirror_y_; }
  [[nodiscard]] bool periodic_x() const { return periodic_x_; }
  [[nodiscard]] double periodic_lo() const { return periodic_lo_; }
  [[nodiscard]] double periodic_hi() const { return periodic_hi_; }

  /// Moves the particles (x[i], i < n) that have left the periodic interval back into it by one
  /// period. Returns whether any moved (their neighbours change: the list must be rebuilt).
  bool wrap_periodic(double* x, std::size_t n) const;

  /// Makes the ghosts of n real particles at (x[i], y[i]): every image of each particle within
  /// `radius` of a boundary, in particle order (the order fixes the ghosts' indices, and with
  /// them the order of every pair sum).
  void make(const double* x, const double* y, std::size_t n, double radius);

  /// Ghosts made by the last make().
  [[nodiscard]] std::size_t size() const { return source_.size(); }
  /// The real particle ghost k is an image of.
  [[nodiscard]] std::uint32_t source(std::size_t k) const { return source_[k]; }
  [[nodiscard]] GhostImage image(std::size_t k) const { return image_[k]; }
  /// How ghost k maps its source's coordinates.
  [[nodiscard]] GhostMap map(std::size_t k) const;

 private:
  void add(std::size_t i, GhostImage image);
  bool mirror_x_ = false, mirror_y_ = false;
  bool periodic_x_ = false;
  double periodic_lo_ = 0, periodic_hi_ = 0;
  std::vector<std::uint32_t> source_;
  std::vector<GhostImage> image_;
};

}  // namespace sphield::solver
