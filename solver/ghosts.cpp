#include "solver/ghosts.hpp"

namespace sphield::solver {

void Ghosts::add(std::size_t i, GhostImage image) {
  source_.push_back(static_cast<std::uint32_t>(i));
  image_.push_back(image);
}

void Ghosts::make(const double* x, const double* y, std::size_t n, double radius) {
  source_.clear();
  image_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const bool near_x = mirror_x_ && x[i] < radius;
    const bool near_y = mirror_y_ && y[i] < radius;
    if (near_x) add(i, GhostImage::mirror_x);
    if (near_y) add(i, GhostImage::mirror_y);
    if (near_x && near_y) add(i, GhostImage::mirror_xy);
    if (periodic_x_) {
      if (x[i] < periodic_lo_ + radius) add(i, GhostImage::periodic_low);
      if (x[i] >= periodic_hi_ - radius) add(i, GhostImage::periodic_high);
    }
  }
}

bool Ghosts::wrap_periodic(double* x, std::size_t n) const {
  if (!periodic_x_) return false;
  const double period = periodic_hi_ - periodic_lo_;
  bool moved = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] < periodic_lo_) {
      x[i] += period;
      moved = true;
    }
    if (x[i] >= periodic_hi_) {
      x[i] -= period;
      moved = true;
    }
  }
  return moved;
}

GhostMap Ghosts::map(std::size_t k) const {
  switch (image_[k]) {
    case GhostImage::mirror_x:
      return {-1.0, 1.0, 0.0};
    case GhostImage::mirror_y:
      return {1.0, -1.0, 0.0};
    case GhostImage::mirror_xy:
      return {-1.0, -1.0, 0.0};
    case GhostImage::periodic_low:
      return {1.0, 1.0, periodic_hi_ - periodic_lo_};
    case GhostImage::periodic_high:
      return {1.0, 1.0, periodic_lo_ - periodic_hi_};
  }
  return {};
}

}  // namespace sphield::solver
