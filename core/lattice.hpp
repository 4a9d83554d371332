#pragma once
// Regular particle lattices for one body, aligned with the body's own faces.
//
// A body is sampled in its local frame (u, v, w) — w its axis (a plate's thickness direction, a
// projectile's velocity direction), u the lateral axis that becomes x (or the radius r in
// axisymmetric runs), v the second lateral axis (3-D only; 2-D lattices sit on v = 0).
// The lattice is a grid of cells that spans the body's local bounding box exactly: along each
// local axis, n = max(1, round(extent / pitch)) cells of size extent / n. A plate of thickness t
// therefore holds a whole number of cells through its thickness, its pitch along w adjusted to
// t / n (per body), and the first and last rows sit half a cell inside its faces.
//
// Kinds (spacing s = the nearest-neighbour distance; 2-D and 3-D names are synonyms, so that
// square = cubic and hexagonal = close_packed in the other dimension):
//   square (2-D), cubic (3-D)   one site at every cell centre; pitch s on every axis.
//   hexagonal (2-D)             rows parallel to the body's faces: lateral cells of s/2 and rows
//                               of s*sqrt(3)/2; a site at the centre of every cell with i + k
//                               even, so alternate rows are shifted by s/2. Each site owns two
//                               cells. The lateral cell count is made even so that rows of a
//                               rectangle tile it exactly.
//   close_packed (3-D)          face-centred cubic with its (001) planes parallel to the body's
//                               faces: cubic cells of s/sqrt(2), a site at the centre of every
//                               cell with i + j + k even; each site owns two cells (lateral count
//                               along u made even, as above).
// "Particles through the thickness" of a plate is the number of rows (planes) along w.
#include <array>
#include <cstddef>

#include "core/case.hpp"
#include "core/particle_set.hpp"

namespace sphield::core {

struct LatticeGrid {
  int dims = 2;                       // 2: axes u, w (v = 0); 3: u, v, w
  std::array<int, 3> cells{1, 1, 1};  // along u, v, w (cells[1] = 1 in 2-D)
  Vec3d lower{0, 0, 0};               // local coordinates of the grid's lower corner
  Vec3d cell_size{0, 0, 0};           // along u, v, w (cell_size[1] unused in 2-D)
  bool checkerboard = false;          // a site only where the cell-index sum is even

  /// Cell area (2-D, m^2) or volume (3-D, m^3) owned by one site (two cells on a checkerboard).
  [[nodiscard]] double site_measure() const;
  /// Upper bound on the number of sites.
  [[nodiscard]] std::size_t cell_count() const;
  /// Sites along the local axis (u = 0, v = 1, w = 2): the number of cell rows.
  [[nodiscard]] int rows(int axis) const { return cells[static_cast<std::size_t>(axis)]; }

  /// Calls visit(const Vec3d& local) for every site, in order u fastest, then v, then w.
  template <class Visit>
  void for_each_site(Visit&& visit) const {
    const int nv = dims == 3 ? cells[1] : 1;
    for (int k = 0; k < cells[2]; ++k) {
      const double w = lower[2] + (k + 0.5) * cell_size[2];
      for (int j = 0; j < nv; ++j) {
        const double v = dims == 3 ? lower[1] + (j + 0.5) * cell_size[1] : 0.0;
        for (int i = 0; i < cells[0]; ++i) {
          if (checkerboard && ((i + j + k) % 2) != 0) continue;
          const double u = lower[0] + (i + 0.5) * cell_size[0];
          visit(Vec3d{u, v, w});
        }
      }
    }
  }
};

/// Nominal cell pitch of a lattice kind along the lateral (u, v) and stacking (w) axes.
struct LatticePitch {
  double lateral = 0;
  double stacking = 0;
  bool checkerboard = false;
};
[[nodiscard]] LatticePitch lattice_pitch(Lattice kind, int dims, double spacing);

/// The grid of a body whose local bounding box is [lower, upper] (the v range is ignored in
/// 2-D). Throws std::invalid_argument for a non-positive spacing or an inverted box.
[[nodiscard]] LatticeGrid make_lattice_grid(Lattice kind, int dims, double spacing,
                                            const Vec3d& lower, const Vec3d& upper);

/// The number of rows a plate of this thickness gets along w (what make_lattice_grid yields).
[[nodiscard]] int rows_through_thickness(Lattice kind, int dims, double spacing, double thickness);

}  // namespace sphield::core
