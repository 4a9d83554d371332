#include "core/lattice.hpp"

#include <cmath>
#include <stdexcept>

namespace sphield::core {

namespace {

bool is_close_packed(Lattice kind) {
  return kind == Lattice::hexagonal || kind == Lattice::close_packed;
}

int cells_along(double extent, double pitch, bool even) {
  if (even) {
    const long half = std::lround(extent / (2.0 * pitch));
    return 2 * static_cast<int>(half < 1 ? 1 : half);
  }
  const long n = std::lround(extent / pitch);
  return static_cast<int>(n < 1 ? 1 : n);
}

}  // namespace

double LatticeGrid::site_measure() const {
  double m = cell_size[0] * cell_size[2];
  if (dims == 3) m *= cell_size[1];
  return checkerboard ? 2.0 * m : m;
}

std::size_t LatticeGrid::cell_count() const {
  std::size_t n = static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[2]);
  if (dims == 3) n *= static_cast<std::size_t>(cells[1]);
  return n;
}

LatticePitch lattice_pitch(Lattice kind, int dims, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument("lattice spacing must be > 0");
  if (!is_close_packed(kind)) return {spacing, spacing, false};
  if (dims == 3) {
    const double d = spacing / std::sqrt(2.0);  // FCC: cubic cells of a/2, a = s*sqrt(2)
    return {d, d, true};
  }
  return {0.5 * spacing, 0.5 * std::sqrt(3.0) * spacing, true};  // hexagonal rows
}

LatticeGrid make_lattice_grid(Lattice kind, int dims, double spacing, const Vec3d& lower,
                              const Vec3d& upper) {
  if (dims != 2 && dims != 3) throw std::invalid_argument("lattice dimension must be 2 or 3");
  const LatticePitch pitch = lattice_pitch(kind, dims, spacing);
  LatticeGrid g;
  g.dims = dims;
  g.checkerboard = pitch.checkerboard;
  g.lower = lower;
  for (int axis = 0; axis < 3; ++axis) {
    const auto a = static_cast<std::size_t>(axis);
    if (axis == 1 && dims == 2) {
      g.cells[a] = 1;
      g.lower[a] = 0.0;
      g.cell_size[a] = 0.0;
      continue;
    }
    const double extent = upper[a] - lower[a];
    if (!(extent > 0)) throw std::invalid_argument("lattice box must have a positive extent");
    const double p = axis == 2 ? pitch.stacking : pitch.lateral;
    // On a checkerboard an even count along u makes each row tile a rectangle exactly.
    g.cells[a] = cells_along(extent, p, pitch.checkerboard && axis == 0);
    g.cell_size[a] = extent / g.cells[a];
  }
  return g;
}

int rows_through_thickness(Lattice kind, int dims, double spacing, double thickness) {
  return cells_along(thickness, lattice_pitch(kind, dims, spacing).stacking, false);
}

}  // namespace sphield::core
