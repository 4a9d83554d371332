// Layer integrity: intact part, occupancy grid, through path, hole, material behind, spall.
#include "postproc/layer_integrity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "postproc/particle_state.hpp"

namespace sphield::postproc {

std::string_view to_string(FailureMode mode) {
  switch (mode) {
    case FailureMode::none:
      return "none";
    case FailureMode::detached_spall:
      return "detached_spall";
    case FailureMode::perforation:
      return "perforation";
  }
  throw std::logic_error("to_string: unhandled FailureMode");
}

namespace {

constexpr double rim_band_spacings = 1.5;
constexpr double max_grid_cells = 2e7;

// The occupancy grid. Grid axis d is position component d (2-D: x lateral, y axial; 3-D: x, y
// lateral, z axial), so the axial grid axis is dims - 1.
struct Grid {
  int dims = 2;
  double c = 0;
  std::array<double, 3> lo{0, 0, 0};
  std::array<std::int64_t, 3> n{1, 1, 1};

  [[nodiscard]] int axial() const { return dims - 1; }
  [[nodiscard]] std::int64_t cells() const { return n[0] * n[1] * n[2]; }
  [[nodiscard]] std::int64_t index(const std::array<std::int64_t, 3>& i) const {
    return (i[2] * n[1] + i[1]) * n[0] + i[0];
  }
  [[nodiscard]] double centre(int d, std::int64_t i) const {
    return lo[static_cast<std::size_t>(d)] + (static_cast<double>(i) + 0.5) * c;
  }
  [[nodiscard]] std::int64_t coordinate(int d, double x) const {
    return static_cast<std::int64_t>(std::floor((x - lo[static_cast<std::size_t>(d)]) / c));
  }
};

enum class Where { outside_laterally, before, inside, after };

Where locate(const Grid& g, const Vec3d& x, std::array<std::int64_t, 3>& idx) {
  idx = {0, 0, 0};
  for (int d = 0; d < g.dims; ++d) {
    const auto ud = static_cast<std::size_t>(d);
    idx[ud] = g.coordinate(d, x[ud]);
    if (d != g.axial() && (idx[ud] < 0 || idx[ud] >= g.n[ud])) return Where::outside_laterally;
  }
  const auto a = static_cast<std::size_t>(g.axial());
  if (idx[a] < 0) return Where::before;
  if (idx[a] >= g.n[a]) return Where::after;
  return Where::inside;
}

// Breadth-first flood of open cells from the open cells of one axial end row.
std::vector<char> flood(const Grid& g, const std::vector<char>& solid, bool from_front) {
  std::vector<char> reached(solid.size(), 0);
  std::vector<std::int64_t> queue;
  const auto a = static_cast<std::size_t>(g.axial());
  const std::int64_t row = from_front ? 0 : g.n[a] - 1;
  std::array<std::int64_t, 3> i{0, 0, 0};
  i[a] = row;
  const std::size_t l1 = g.dims == 3 ? 1 : 2;  // second lateral axis (unit extent in 2-D)
  for (i[l1] = 0; i[l1] < g.n[l1]; ++i[l1]) {
    for (i[0] = 0; i[0] < g.n[0]; ++i[0]) {
      const auto k = g.index(i);
      if (!solid[static_cast<std::size_t>(k)]) {
        reached[static_cast<std::size_t>(k)] = 1;
        queue.push_back(k);
      }
    }
  }
  const std::array<std::int64_t, 3> stride{1, g.n[0], g.n[0] * g.n[1]};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int64_t k = queue[head];
    std::array<std::int64_t, 3> c{k % g.n[0], (k / g.n[0]) % g.n[1], k / (g.n[0] * g.n[1])};
    for (int d = 0; d < g.dims; ++d) {
      const auto ud = static_cast<std::size_t>(d);
      for (const int step : {-1, 1}) {
        const std::int64_t ci = c[ud] + step;
        if (ci < 0 || ci >= g.n[ud]) continue;
        const std::int64_t nk = k + step * stride[ud];
        const auto unk = static_cast<std::size_t>(nk);
        if (solid[unk] || reached[unk]) continue;
        reached[unk] = 1;
        queue.push_back(nk);
      }
    }
  }
  return reached;
}

/// The layer's particles and its intact part.
struct LayerParts {
  std::vector<std::size_t> members;         // the layer body's particles
  std::vector<std::size_t> intact_members;  // those of the intact part
  double intact_axial_min = std::numeric_limits<double>::infinity();
  double intact_axial_max = -std::numeric_limits<double>::infinity();
  double cover_max = 0;  // the largest cover radius F h / 2 of the intact part's particles
};

/// The layer body's particles, its mass and its broken, failed and damaged-not-failed mass
/// fractions (into `out`).
std::vector<std::size_t> layer_members(const ParticleSet& ps, const LayerFrame& layer,
                                       const std::vector<char>& broken, LayerIntegrity& out) {
  const auto failed_it = ps.scalars.find("failed");
  const std::vector<double> damage = particle_damage(ps);
  double broken_mass = 0;
  double failed_mass = 0;
  double damaged_mass = 0;
  std::vector<std::size_t> members;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.body[i] != layer.body) continue;
    members.push_back(i);
    out.mass_kg += ps.mass[i];
    if (broken[i]) broken_mass += ps.mass[i];
    const bool failed = failed_it != ps.scalars.end() && failed_it->second[i] > 0.5;
    if (failed) failed_mass += ps.mass[i];
    if (!failed && damage[i] >= damaged_not_failed_threshold) damaged_mass += ps.mass[i];
  }
  if (out.mass_kg > 0) {
    out.failed_fraction = broken_mass / out.mass_kg;
    out.failed_flag_fraction = failed_mass / out.mass_kg;
    out.damaged_not_failed_fraction = damaged_mass / out.mass_kg;
  }
  return members;
}

/// The intact part: the same-body fragments holding an unbroken rim particle (lateral distance
/// >= half width - 1.5 s). Marks out.intact, sums its mass and gives the rear-face deflection.
LayerParts find_intact_part(const ParticleSet& ps, const LayerFrame& layer,
                            const std::vector<char>& broken, const Components& same_body, double s,
                            double f, LayerIntegrity& out) {
  LayerParts parts;
  parts.members = layer_members(ps, layer, broken, out);
  const auto ax = static_cast<std::size_t>(axial_axis(ps.dimension));
  std::vector<char> rim_fragment(same_body.count, 0);
  for (const auto i : parts.members) {
    if (!broken[i] && lateral_distance(ps.dimension, ps.position[i]) >=
                          layer.half_width_m - rim_band_spacings * s) {
      rim_fragment[static_cast<std::size_t>(same_body.label[i])] = 1;
    }
  }
  for (const auto i : parts.members) {
    if (broken[i] || !rim_fragment[static_cast<std::size_t>(same_body.label[i])]) continue;
    out.intact[i] = 1;
    parts.intact_members.push_back(i);
    out.intact_mass_kg += ps.mass[i];
    parts.intact_axial_min = std::min(parts.intact_axial_min, ps.position[i][ax]);
    parts.intact_axial_max = std::max(parts.intact_axial_max, ps.position[i][ax]);
    parts.cover_max = std::max(parts.cover_max, 0.5 * f * ps.smoothing_length[i]);
  }
  if (!parts.intact_members.empty()) {
    out.max_deflection_m = std::max(0.0, parts.intact_axial_max - layer.reference_rear_axial_m);
  }
  return parts;
}

/// The occupancy grid: cells of s/2 (coarser beyond max_grid_cells) over the plate laterally
/// (within its half width and its particles: a symmetry plane or the axis bounds it) and
/// axially over the intact part and its cover radius (without one, the layer's original faces).
Grid occupancy_grid(const ParticleSet& ps, const LayerFrame& layer, const LayerParts& parts,
                    double s) {
  const Dimension dim = ps.dimension;
  const int dims = core::spatial_dimension(dim);
  const auto ax = static_cast<std::size_t>(axial_axis(dim));
  const double hw = layer.half_width_m;
  Grid g;
  g.dims = dims;
  g.c = 0.5 * s;
  std::array<double, 3> hi{0, 0, 0};
  for (int d = 0; d < dims - 1; ++d) {
    const auto ud = static_cast<std::size_t>(d);
    double pmin = std::numeric_limits<double>::infinity();
    double pmax = -std::numeric_limits<double>::infinity();
    for (const auto i : parts.members) {
      pmin = std::min(pmin, ps.position[i][ud]);
      pmax = std::max(pmax, ps.position[i][ud]);
    }
    if (parts.members.empty()) pmin = -hw, pmax = hw;
    // The plate's lateral extent, bounded by a symmetry plane where the particles stop at one
    // (3-D) and by the axis (axisymmetric: r >= 0, whatever was removed around it).
    g.lo[ud] = dim == Dimension::axisymmetric ? 0.0 : std::max(-hw, pmin - 0.5 * s);
    hi[ud] = std::min(hw, pmax + 0.5 * s);
  }
  if (!parts.intact_members.empty()) {
    g.lo[ax] = parts.intact_axial_min - parts.cover_max - g.c;
    hi[ax] = parts.intact_axial_max + parts.cover_max + g.c;
  } else {
    g.lo[ax] = layer.front_m - g.c;
    hi[ax] = layer.rear_m + g.c;
  }
  auto size_grid = [&]() {
    for (int d = 0; d < dims; ++d) {
      const auto ud = static_cast<std::size_t>(d);
      g.n[ud] = std::max<std::int64_t>(
          1, static_cast<std::int64_t>(std::ceil((hi[ud] - g.lo[ud]) / g.c)));
    }
  };
  size_grid();
  if (static_cast<double>(g.cells()) > max_grid_cells) {
    g.c *= std::pow(static_cast<double>(g.cells()) / max_grid_cells, 1.0 / dims);
    size_grid();
  }
  return g;
}

/// Per cell, the nearest layer particle p within its cover radius F h_p / 2 (-1: none).
std::vector<std::int32_t> cell_owners(const ParticleSet& ps, const Grid& g,
                                      const std::vector<std::size_t>& members, double f) {
  const auto cells = static_cast<std::size_t>(g.cells());
  std::vector<float> best(cells, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> owner(cells, -1);
  for (const auto p : members) {
    const double r = 0.5 * f * ps.smoothing_length[p];
    std::array<std::int64_t, 3> lo_i{0, 0, 0};
    std::array<std::int64_t, 3> hi_i{0, 0, 0};
    bool empty = false;
    for (int d = 0; d < g.dims; ++d) {
      const auto ud = static_cast<std::size_t>(d);
      lo_i[ud] = std::max<std::int64_t>(0, g.coordinate(d, ps.position[p][ud] - r));
      hi_i[ud] = std::min<std::int64_t>(g.n[ud] - 1, g.coordinate(d, ps.position[p][ud] + r));
      if (lo_i[ud] > hi_i[ud]) empty = true;
    }
    if (empty) continue;
    std::array<std::int64_t, 3> i{0, 0, 0};
    for (i[2] = lo_i[2]; i[2] <= hi_i[2]; ++i[2]) {
      for (i[1] = lo_i[1]; i[1] <= hi_i[1]; ++i[1]) {
        for (i[0] = lo_i[0]; i[0] <= hi_i[0]; ++i[0]) {
          double d2 = 0;
          for (int d = 0; d < g.dims; ++d) {
            const double dx = g.centre(d, i[static_cast<std::size_t>(d)]) -
                              ps.position[p][static_cast<std::size_t>(d)];
            d2 += dx * dx;
          }
          const auto k = static_cast<std::size_t>(g.index(i));
          if (d2 < r * r && d2 < static_cast<double>(best[k])) {
            best[k] = static_cast<float>(d2);
            owner[k] = static_cast<std::int32_t>(p);
          }
        }
      }
    }
  }
  return owner;
}

/// The cells to keep closed in the floods: the solid cells and the open cells outside the
/// plate. The grid is a box around the plate, and a 3-D layer is a disk: the box's corners
/// beyond the disk are open from the front row to the rear, and so is the fringe of cells
/// between the staircase edge of the disk's lattice and the box, which is no hole. Open cells
/// reached from the grid's outer lateral faces (not the axis or a symmetry plane) through open
/// cells without entering the plate inside its rim band (lateral distance < half width -
/// rim_band_spacings s) are outside: the plate's edge, however far it was pulled in, but never
/// a hole or crack inside the rim band.
std::vector<char> closed_cells(const Grid& g, const std::vector<char>& solid, Dimension dim,
                               double hw, double s) {
  std::vector<char> closed = solid;
  const auto ax = static_cast<std::size_t>(g.axial());
  const double band = hw - rim_band_spacings * s;
  auto may_enter = [&](const std::array<std::int64_t, 3>& i) {
    if (closed[static_cast<std::size_t>(g.index(i))]) return false;
    Vec3d x{0, 0, 0};
    for (std::size_t d = 0; d < ax; ++d) x[d] = g.centre(static_cast<int>(d), i[d]);
    return lateral_distance(dim, x) >= band;
  };
  // The low side of a lateral axis is a mirror (the axis, a symmetry plane) where the grid
  // starts at 0 rather than at the plate's far edge (as row_diameter_3d tells it).
  std::array<bool, 2> low_outer{true, true};
  for (std::size_t d = 0; d < ax; ++d) {
    low_outer[d] = !(g.lo[d] > -hw + s && std::abs(g.lo[d]) <= s);
  }
  std::vector<std::array<std::int64_t, 3>> queue;
  auto visit = [&](const std::array<std::int64_t, 3>& i) {
    if (!may_enter(i)) return;
    closed[static_cast<std::size_t>(g.index(i))] = 1;
    queue.push_back(i);
  };
  std::array<std::int64_t, 3> i{0, 0, 0};
  for (i[2] = 0; i[2] < g.n[2]; ++i[2]) {
    for (i[1] = 0; i[1] < g.n[1]; ++i[1]) {
      for (i[0] = 0; i[0] < g.n[0]; ++i[0]) {
        bool face = false;
        for (std::size_t d = 0; d < ax; ++d) {
          face = face || i[d] == g.n[d] - 1 || (low_outer[d] && i[d] == 0);
        }
        if (face) visit(i);
      }
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto c = queue[head];
    for (std::size_t d = 0; d < static_cast<std::size_t>(g.dims); ++d) {
      for (const int step : {-1, 1}) {
        auto j = c;
        j[d] += step;
        if (j[d] < 0 || j[d] >= g.n[d]) continue;
        visit(j);
      }
    }
  }
  return closed;
}

/// Whether the open cells reached from the front row (`front`) include a cell of the rear row.
bool reaches_rear_row(const Grid& g, const std::vector<char>& front) {
  const auto ax = static_cast<std::size_t>(g.axial());
  std::array<std::int64_t, 3> i{0, 0, 0};
  i[ax] = g.n[ax] - 1;
  const std::size_t l1 = g.dims == 3 ? 1 : 2;
  for (i[l1] = 0; i[l1] < g.n[l1]; ++i[l1]) {
    for (i[0] = 0; i[0] < g.n[0]; ++i[0]) {
      if (front[static_cast<std::size_t>(g.index(i))]) return true;
    }
  }
  return false;
}

/// The open cells and the particles that own the cells around them.
struct OpenRegion {
  const Grid& g;
  const std::vector<char>& solid;
  const std::vector<char>& front;  // open cells connected to the front row
  const std::vector<char>& rear;   // open cells connected to the rear row
  const std::vector<std::int32_t>& owner;
  [[nodiscard]] bool through(std::size_t k) const { return front[k] && rear[k]; }
};

/// 2-D: the width of the through region in the axial row i[ax], from the edge of its bounding
/// particle on one side to the other's (axisymmetric: twice the radius of the opening's edge);
/// empty when the row has no through cell.
std::optional<double> row_width_2d(const ParticleSet& ps, const OpenRegion& o,
                                   std::array<std::int64_t, 3> i, double s) {
  const Grid& g = o.g;
  std::int64_t imin = -1;
  std::int64_t imax = -1;
  for (i[0] = 0; i[0] < g.n[0]; ++i[0]) {
    if (o.through(static_cast<std::size_t>(g.index(i)))) {
      if (imin < 0) imin = i[0];
      imax = i[0];
    }
  }
  if (imin < 0) return std::nullopt;
  auto edge = [&](std::int64_t col, double fallback, double sign) {
    if (col < 0 || col >= g.n[0]) return fallback;
    std::array<std::int64_t, 3> j = i;
    j[0] = col;
    const auto k = static_cast<std::size_t>(g.index(j));
    return o.owner[k] >= 0 ? ps.position[static_cast<std::size_t>(o.owner[k])][0] + sign * 0.5 * s
                           : fallback;
  };
  const double upper = edge(imax + 1, g.lo[0] + static_cast<double>(g.n[0]) * g.c, -1.0);
  if (ps.dimension == Dimension::axisymmetric) return 2.0 * upper;
  return upper - edge(imin - 1, g.lo[0], +1.0);
}

/// 3-D: the diameter of the circle of the through region's area in the axial row i[2]
/// (mirrored across symmetry planes) plus twice the mean gap between the region's boundary
/// faces and the bounding particles' edges; empty when the row has no through cell.
std::optional<double> row_diameter_3d(const ParticleSet& ps, const OpenRegion& o,
                                      std::array<std::int64_t, 3> i, double s, double hw) {
  const Grid& g = o.g;
  std::size_t open_cells = 0;
  double gap_sum = 0;
  std::size_t faces = 0;
  for (i[1] = 0; i[1] < g.n[1]; ++i[1]) {
    for (i[0] = 0; i[0] < g.n[0]; ++i[0]) {
      if (!o.through(static_cast<std::size_t>(g.index(i)))) continue;
      ++open_cells;
      for (std::size_t d = 0; d < 2; ++d) {
        for (const int step : {-1, 1}) {
          std::array<std::int64_t, 3> j = i;
          j[d] += step;
          if (j[d] < 0 || j[d] >= g.n[d]) continue;
          const auto nk = static_cast<std::size_t>(g.index(j));
          if (!o.solid[nk]) continue;
          std::array<double, 2> face{g.centre(0, i[0]), g.centre(1, i[1])};
          face[d] += 0.5 * step * g.c;
          const auto& bound = ps.position[static_cast<std::size_t>(o.owner[nk])];
          gap_sum += std::hypot(face[0] - bound[0], face[1] - bound[1]) - 0.5 * s;
          ++faces;
        }
      }
    }
  }
  if (open_cells == 0) return std::nullopt;
  double mirror = 1.0;
  for (std::size_t d = 0; d < 2; ++d) {
    if (g.lo[d] > -hw + s && std::abs(g.lo[d]) <= s) mirror *= 2.0;
  }
  const double area = static_cast<double>(open_cells) * g.c * g.c * mirror;
  const double gap = faces > 0 ? gap_sum / static_cast<double>(faces) : 0.0;
  return 2.0 * std::sqrt(area / std::numbers::pi) + 2.0 * gap;
}

/// The hole diameter: the narrowest axial row of the through region.
double hole_diameter(const ParticleSet& ps, const OpenRegion& o, double s, double hw) {
  const Grid& g = o.g;
  const auto ax = static_cast<std::size_t>(g.axial());
  double narrowest = std::numeric_limits<double>::infinity();
  std::array<std::int64_t, 3> i{0, 0, 0};
  for (i[ax] = 0; i[ax] < g.n[ax]; ++i[ax]) {
    const auto width = g.dims == 2 ? row_width_2d(ps, o, i, s) : row_diameter_3d(ps, o, i, s, hw);
    if (width) narrowest = std::min(narrowest, std::max(0.0, *width));
  }
  return std::isfinite(narrowest) ? narrowest : 0.0;
}

/// Whether x is in the rear region: open cells connected to the grid's rear row, or past that
/// row behind one of its open cells (not behind the columns closed outside the plate: debris
/// that flew past a 3-D disk's edge is not behind it).
bool in_rear_region(const Grid& g, const std::vector<char>& rear, const Vec3d& x) {
  std::array<std::int64_t, 3> idx{0, 0, 0};
  switch (locate(g, x, idx)) {
    case Where::after:
      idx[static_cast<std::size_t>(g.axial())] = g.n[static_cast<std::size_t>(g.axial())] - 1;
      return rear[static_cast<std::size_t>(g.index(idx))] != 0;
    case Where::inside:
      return rear[static_cast<std::size_t>(g.index(idx))] != 0;
    default:
      return false;
  }
}

/// Material of other bodies behind the layer: more than its own h past the original rear
/// face, moving in +axial, in the rear region.
void measure_material_behind(const ParticleSet& ps, const LayerFrame& layer, const Grid& g,
                             const std::vector<char>& rear, LayerIntegrity& out) {
  const auto ax = static_cast<std::size_t>(g.axial());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.body[i] == layer.body) continue;
    if (ps.position[i][ax] <= layer.rear_m + ps.smoothing_length[i]) continue;
    if (!(ps.velocity[i][ax] > 0.0)) continue;
    if (!in_rear_region(g, rear, ps.position[i])) continue;
    out.material_behind_mass_kg += ps.mass[i];
    ++out.material_behind_particles;
  }
}

/// Detached fragments of the layer leaving its rear face: same-body fragments outside the
/// intact part, centre past the original rear face, faster than the velocity threshold, out of
/// contact with the intact part and more than half in the rear region. Marks out.spall.
void find_detached_spall(const ParticleSet& ps, const LayerFrame& layer, const LayerParts& parts,
                         const Grid& g, const std::vector<char>& rear, const Components& same_body,
                         const Components& contact, const PostOptions& options,
                         LayerIntegrity& out) {
  const auto ax = static_cast<std::size_t>(g.axial());
  struct Candidate {
    double mass = 0, axial_moment = 0, axial_momentum = 0, behind_mass = 0;
    bool attached = false, seen = false;
  };
  std::vector<char> contact_with_intact(contact.count, 0);
  for (const auto p : parts.intact_members) {
    contact_with_intact[static_cast<std::size_t>(contact.label[p])] = 1;
  }
  std::vector<Candidate> candidates(same_body.count);
  for (const auto i : parts.members) {
    if (out.intact[i]) continue;
    auto& cand = candidates[static_cast<std::size_t>(same_body.label[i])];
    cand.seen = true;
    const double m = ps.mass[i];
    cand.mass += m;
    cand.axial_moment += m * ps.position[i][ax];
    cand.axial_momentum += m * ps.velocity[i][ax];
    if (in_rear_region(g, rear, ps.position[i])) cand.behind_mass += m;
    if (contact_with_intact[static_cast<std::size_t>(contact.label[i])]) cand.attached = true;
  }
  std::vector<char> is_spall(candidates.size(), 0);
  for (std::size_t fr = 0; fr < candidates.size(); ++fr) {
    const auto& cand = candidates[fr];
    if (!cand.seen || !(cand.mass > 0)) continue;
    const double centre = cand.axial_moment / cand.mass;
    const double velocity = cand.axial_momentum / cand.mass;
    if (centre > layer.rear_m && velocity > options.velocity_threshold_m_s && !cand.attached &&
        cand.behind_mass > 0.5 * cand.mass) {
      is_spall[fr] = 1;
      out.spall_mass_kg += cand.mass;
      ++out.spall_fragments;
    }
  }
  for (const auto i : parts.members) {
    if (!out.intact[i] && is_spall[static_cast<std::size_t>(same_body.label[i])]) out.spall[i] = 1;
  }
}

}  // namespace

LayerIntegrity analyse_layer(const ParticleSet& ps, const ShieldFrame& frame,
                             std::size_t layer_index, const std::vector<char>& broken,
                             const Components& same_body, const Components& contact,
                             const PostOptions& options) {
  if (layer_index >= frame.layers.size()) throw std::out_of_range("analyse_layer: layer index");
  const LayerFrame& layer = frame.layers[layer_index];
  const std::size_t n = ps.size();
  if (broken.size() != n || same_body.label.size() != n || contact.label.size() != n) {
    throw std::invalid_argument("analyse_layer: mask sizes differ from the particle count");
  }
  const double s = frame.spacing_m;
  LayerIntegrity out;
  out.layer_index = layer_index;
  out.intact.assign(n, 0);
  out.spall.assign(n, 0);

  const LayerParts parts =
      find_intact_part(ps, layer, broken, same_body, s, options.link_factor, out);
  const Grid g = occupancy_grid(ps, layer, parts, s);
  const auto owner = cell_owners(ps, g, parts.members, options.link_factor);
  std::vector<char> solid(owner.size(), 0);
  for (std::size_t k = 0; k < owner.size(); ++k) {
    solid[k] = owner[k] >= 0 && out.intact[static_cast<std::size_t>(owner[k])] ? 1 : 0;
  }
  const auto closed = closed_cells(g, solid, ps.dimension, layer.half_width_m, s);
  const auto front = flood(g, closed, true);
  const auto rear = flood(g, closed, false);
  out.through_path = reaches_rear_row(g, front);
  if (out.through_path) {
    out.hole_diameter_m =
        hole_diameter(ps, OpenRegion{g, solid, front, rear, owner}, s, layer.half_width_m);
  }
  measure_material_behind(ps, layer, g, rear, out);
  find_detached_spall(ps, layer, parts, g, rear, same_body, contact, options, out);

  if (out.through_path || out.material_behind_particles > 0) {
    out.mode = FailureMode::perforation;
  } else if (out.spall_fragments > 0) {
    out.mode = FailureMode::detached_spall;
  }
  return out;
}

Components contact_components(const ParticleSet& particles, double link_factor) {
  return link_components(particles, std::vector<char>(particles.size(), 0), {link_factor, false});
}

}  // namespace sphield::postproc
