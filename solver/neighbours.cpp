#include "solver/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace sphield::solver {
namespace {

struct Grid {
  int dim = 2;
  std::array<double, 3> lo{};
  double cell = 1;
  std::array<std::int64_t, 3> n{1, 1, 1};

  [[nodiscard]] std::array<std::int64_t, 3> coords(const PointsView& p, std::size_t i) const {
    std::array<std::int64_t, 3> c{0, 0, 0};
    const double* xs[3] = {p.x, p.y, p.z};
    for (int d = 0; d < dim; ++d) {
      auto k = static_cast<std::int64_t>(std::floor((xs[d][i] - lo[d]) / cell));
      c[d] = std::clamp<std::int64_t>(k, 0, n[d] - 1);
    }
    return c;
  }
  [[nodiscard]] std::int64_t index(const std::array<std::int64_t, 3>& c) const {
    return (c[2] * n[1] + c[1]) * n[0] + c[0];
  }
  [[nodiscard]] std::int64_t cells() const { return n[0] * n[1] * n[2]; }
};

Grid make_grid(const PointsView& p, double cell) {
  Grid g;
  g.dim = p.dim;
  const double* xs[3] = {p.x, p.y, p.z};
  std::array<double, 3> hi{};
  for (int d = 0; d < p.dim; ++d) {
    double lo = std::numeric_limits<double>::max(), h = std::numeric_limits<double>::lowest();
    const double* x = xs[d];
    const auto n = static_cast<std::int64_t>(p.size);
#pragma omp parallel for reduction(min : lo) reduction(max : h) schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      lo = std::min(lo, x[i]);
      h = std::max(h, x[i]);
    }
    if (p.size == 0) lo = h = 0;
    g.lo[d] = lo;
    hi[d] = h;
  }
  // Cell edge >= radius; grow it if the box would need far more cells than particles (sparse
  // debris clouds), which keeps memory O(N) at the cost of more candidates.
  g.cell = cell;
  for (;;) {
    std::int64_t total = 1;
    for (int d = 0; d < p.dim; ++d) {
      g.n[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>((hi[d] - g.lo[d]) / g.cell) + 1);
      total *= g.n[d];
    }
    if (total <= std::max<std::int64_t>(64, 8 * static_cast<std::int64_t>(p.size))) break;
    g.cell *= 1.5;
  }
  return g;
}

}  // namespace

namespace {

/// The reach that sets the grid's cell edge (2 x it): the median of up to ~4,096 points taken at
/// a fixed stride (deterministic), so the cells fit the bulk of the particles, not the few
/// largest.
double median_reach(const double* reach, std::size_t size) {
  const std::size_t stride = std::max<std::size_t>(1, size / 4096);
  std::vector<double> sample;
  sample.reserve(size / stride + 1);
  for (std::size_t i = 0; i < size; i += stride) sample.push_back(reach[i]);
  auto mid = sample.begin() + static_cast<std::ptrdiff_t>(sample.size() / 2);
  std::nth_element(sample.begin(), mid, sample.end());
  return *mid;
}

/// cell_reach[c] = the largest reach among the cells within +-w cells of c along every axis (a
/// separable running maximum), from each cell's own largest reach; tmp is work space.
void dilate_cell_reach(const Grid& g, std::int64_t w, std::vector<double>& cell_reach,
                       std::vector<double>& tmp) {
  const std::int64_t stride[3] = {1, g.n[0], g.n[0] * g.n[1]};
  const std::int64_t ncell = g.cells();
  for (int d = 0; d < g.dim; ++d) {
    if (g.n[d] == 1) continue;
    tmp.assign(cell_reach.begin(), cell_reach.end());
    const std::int64_t nd = g.n[d], sd = stride[d];
#pragma omp parallel for schedule(static)
    for (std::int64_t c = 0; c < ncell; ++c) {
      const std::int64_t k = (c / sd) % nd;  // c's coordinate along d
      double m = 0;
      for (std::int64_t o = std::max<std::int64_t>(-w, -k);
           o <= std::min<std::int64_t>(w, nd - 1 - k); ++o)
        m = std::max(m, tmp[static_cast<std::size_t>(c + o * sd)]);
      cell_reach[static_cast<std::size_t>(c)] = m;
    }
  }
}

}  // namespace

void build_neighbour_list(const PointsView& p, std::size_t n_query, double radius,
                          NeighbourList& out) {
  if (!(radius > 0)) throw std::invalid_argument("neighbour search radius must be > 0");
  const std::vector<double> reach(p.size, 0.5 * radius);
  build_neighbour_list(p, n_query, reach.data(), out);
}

void build_neighbour_list(const PointsView& p, std::size_t n_query, const double* reach,
                          NeighbourList& out, const std::uint8_t* skip) {
  const auto npts = static_cast<std::int64_t>(p.size);
  double reach_max = 0;
  bool positive = true;
#pragma omp parallel for reduction(max : reach_max) reduction(&& : positive) schedule(static)
  for (std::int64_t i = 0; i < npts; ++i) {
    const double r = reach[static_cast<std::size_t>(i)];
    positive = positive && r > 0 && std::isfinite(r);
    reach_max = std::max(reach_max, r);
  }
  if (!positive) throw std::invalid_argument("neighbour search reach must be finite and > 0");
  const Grid g = make_grid(p, p.size ? 2.0 * median_reach(reach, p.size) : 1.0);
  const std::int64_t ncell = g.cells();
  // Counting sort of points into cells (scratch arrays kept in `out` between builds).
  auto& cell_of = out.scratch_cell_of;
  auto& cell_start = out.scratch_cell_start;
  auto& sorted = out.scratch_sorted;
  cell_of.resize(p.size);
  cell_start.assign(static_cast<std::size_t>(ncell) + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < npts; ++i)
    cell_of[static_cast<std::size_t>(i)] = g.index(g.coords(p, static_cast<std::size_t>(i)));
  for (std::size_t i = 0; i < p.size; ++i) ++cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
  std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  sorted.resize(p.size);
  {
    auto& fill = out.scratch_fill;
    fill.assign(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < p.size; ++i)
      sorted[fill[static_cast<std::size_t>(cell_of[i])]++] = static_cast<std::uint32_t>(i);
  }
  const int dim = p.dim;
  // Coordinates and reaches in cell order: a cell's candidates are then contiguous in memory.
  {
    const double* xs[3] = {p.x, p.y, p.z};
    for (int d = 0; d < dim; ++d) {
      auto& s = out.scratch_sorted_x[d];
      s.resize(p.size);
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < npts; ++k)
        s[static_cast<std::size_t>(k)] = xs[d][sorted[static_cast<std::size_t>(k)]];
    }
    auto& s = out.scratch_sorted_reach;
    s.resize(p.size);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < npts; ++k)
      s[static_cast<std::size_t>(k)] = reach[sorted[static_cast<std::size_t>(k)]];
  }
  const double* sx = out.scratch_sorted_x[0].data();
  const double* sy = out.scratch_sorted_x[1].data();
  const double* sz = dim == 3 ? out.scratch_sorted_x[2].data() : nullptr;
  const double* sr = out.scratch_sorted_reach.data();
  // The largest reach a partner of a particle in cell c can have: partners lie within
  // R_i + R_j <= 2 reach_max, i.e. within w cells along each axis.
  auto& cell_reach = out.scratch_cell_reach;
  cell_reach.resize(static_cast<std::size_t>(ncell));
#pragma omp parallel for schedule(static)
  for (std::int64_t c = 0; c < ncell; ++c) {
    double m = 0;
    for (std::uint32_t k = cell_start[static_cast<std::size_t>(c)];
         k < cell_start[static_cast<std::size_t>(c) + 1]; ++k)
      m = std::max(m, sr[k]);
    cell_reach[static_cast<std::size_t>(c)] = m;
  }
  const auto window = static_cast<std::int64_t>(std::ceil(2.0 * reach_max / g.cell));
  dilate_cell_reach(g, std::max<std::int64_t>(window, 1), cell_reach, out.scratch_cell_reach_tmp);

  // Appends i's neighbours to buffer[w ...] (growing it as needed) and returns the new end. The
  // candidates are those of the cells that the box x_i +- rho overlaps, rho = R_i + the largest
  // reach around i's cell (every partner lies in it). Each row's cells are consecutive in the
  // cell order. The candidates are tested branch-free: each is written, and the end advances
  // past it only if it is inside R_i + R_j (and not i itself).
  auto visit = [&](std::size_t i, std::vector<std::uint32_t>& buffer, std::size_t w) {
    const auto c = g.coords(p, i);
    const double xi[3] = {p.x[i], p.y[i], dim == 3 ? p.z[i] : 0.0};
    const double ri = reach[i];
    const double rho = ri + cell_reach[static_cast<std::size_t>(g.index(c))];
    std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      // floor is monotone, so a point within rho of x_i along d lies in [lo, hi].
      const auto a = static_cast<std::int64_t>(std::floor((xi[d] - rho - g.lo[d]) / g.cell));
      const auto b = static_cast<std::int64_t>(std::floor((xi[d] + rho - g.lo[d]) / g.cell));
      lo[d] = std::clamp<std::int64_t>(a, 0, g.n[d] - 1);
      hi[d] = std::clamp<std::int64_t>(b, 0, g.n[d] - 1);
    }
    const auto self = static_cast<std::uint32_t>(i);
    for (std::int64_t cz = lo[2]; cz <= hi[2]; ++cz) {
      for (std::int64_t cy = lo[1]; cy <= hi[1]; ++cy) {
        const std::uint32_t k0 = cell_start[static_cast<std::size_t>(g.index({lo[0], cy, cz}))];
        const std::uint32_t k1 = cell_start[static_cast<std::size_t>(g.index({hi[0], cy, cz})) + 1];
        if (buffer.size() < w + (k1 - k0))
          buffer.resize(std::max<std::size_t>(2 * buffer.size(), w + (k1 - k0)));
        std::uint32_t* dst = buffer.data();
        if (dim == 3) {
          for (std::uint32_t k = k0; k < k1; ++k) {
            const double ddx = sx[k] - xi[0], ddy = sy[k] - xi[1], ddz = sz[k] - xi[2];
            const double rr = ri + sr[k];
            const std::uint32_t j = sorted[k];
            dst[w] = j;
            w += static_cast<std::size_t>((ddx * ddx + ddy * ddy + ddz * ddz < rr * rr) &
                                          (j != self));
          }
        } else {
          for (std::uint32_t k = k0; k < k1; ++k) {
            const double ddx = sx[k] - xi[0], ddy = sy[k] - xi[1];
            const double rr = ri + sr[k];
            const std::uint32_t j = sorted[k];
            dst[w] = j;
            w += static_cast<std::size_t>((ddx * ddx + ddy * ddy < rr * rr) & (j != self));
          }
        }
      }
    }
    return w;
  };

  out.radius = 2.0 * reach_max;
  out.offsets.assign(n_query + 1, 0);
  // One visit per particle: each thread appends the lists of its contiguous range of particles
  // to its own buffer (kept between builds), then copies it into place once the offsets are known.
#pragma omp parallel
  {
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    out.scratch_thread.resize(threads);
    auto& buffer = out.scratch_thread[t];
    std::size_t used = 0;  // buffer[0, used) holds this thread's lists (the rest is room)
    const std::size_t lo = n_query * t / threads, hi = n_query * (t + 1) / threads;
    for (std::size_t i = lo; i < hi; ++i) {
      // Deterministic order within each particle's list: by cell, then by index within a cell.
      const std::size_t before = used;
      if (!(skip && skip[i])) used = visit(i, buffer, used);
      out.offsets[i + 1] = static_cast<std::uint32_t>(used - before);
    }
#pragma omp barrier
#pragma omp single
    {
      std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
      const std::size_t total = out.offsets.back();
      if (out.indices.capacity() < total)
        out.indices.reserve(total + total / 4);  // lists grow in an impact
      out.indices.resize(total);
    }
    std::copy(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(used),
              out.indices.begin() + out.offsets[lo]);
  }
}

void build_neighbour_list_brute_force(const PointsView& p, std::size_t n_query, double radius,
                                      NeighbourList& out) {
  out.radius = radius;
  out.offsets.assign(n_query + 1, 0);
  out.indices.clear();
  const double r2 = radius * radius;
  for (std::size_t i = 0; i < n_query; ++i) {
    for (std::size_t j = 0; j < p.size; ++j) {
      if (j == i) continue;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i],
                   dz = p.dim == 3 ? p.z[j] - p.z[i] : 0.0;
      if (dx * dx + dy * dy + dz * dz < r2) out.indices.push_back(static_cast<std::uint32_t>(j));
    }
    out.offsets[i + 1] = static_cast<std::uint32_t>(out.indices.size());
  }
}

void build_neighbour_list_brute_force(const PointsView& p, std::size_t n_query, const double* reach,
                                      NeighbourList& out) {
  out.radius = 0;
  out.offsets.assign(n_query + 1, 0);
  out.indices.clear();
  for (std::size_t i = 0; i < n_query; ++i) {
    for (std::size_t j = 0; j < p.size; ++j) {
      if (j == i) continue;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i],
                   dz = p.dim == 3 ? p.z[j] - p.z[i] : 0.0;
      const double rr = reach[i] + reach[j];
      if (dx * dx + dy * dy + dz * dz < rr * rr)
        out.indices.push_back(static_cast<std::uint32_t>(j));
    }
    out.offsets[i + 1] = static_cast<std::uint32_t>(out.indices.size());
  }
}

namespace {
std::uint64_t spread_bits(std::uint64_t v, int dim) {
  std::uint64_t r = 0;
  const int bits = dim == 3 ? 21 : 32;
  for (int b = 0; b < bits; ++b) r |= ((v >> b) & 1ULL) << (b * dim);
  return r;
}
}  // namespace

std::vector<std::uint32_t> morton_order(const PointsView& p, double cell) {
  const Grid g = make_grid(p, cell);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(p.size);
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(p.size); ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const auto c = g.coords(p, i);
    std::uint64_t key = 0;
    for (int d = 0; d < p.dim; ++d)
      key |= spread_bits(static_cast<std::uint64_t>(c[d]), p.dim) << d;
    keys[i] = {key, static_cast<std::uint32_t>(i)};
  }
  // (key, index) pairs are distinct, so the sorted order is unique: sort one block per thread,
  // then merge the blocks pairwise (in parallel where there are several pairs).
  const std::size_t n = keys.size();
  std::vector<std::size_t> bounds;
#pragma omp parallel
  {
#pragma omp single
    {
      const auto blocks = static_cast<std::size_t>(n >= 4096 ? omp_get_num_threads() : 1);
      for (std::size_t b = 0; b <= blocks; ++b) bounds.push_back(n * b / blocks);
    }
    const auto blocks = static_cast<std::int64_t>(bounds.size() - 1);
#pragma omp for schedule(static)
    for (std::int64_t b = 0; b < blocks; ++b)
      std::sort(
          keys.begin() + static_cast<std::ptrdiff_t>(bounds[static_cast<std::size_t>(b)]),
          keys.begin() + static_cast<std::ptrdiff_t>(bounds[static_cast<std::size_t>(b) + 1]));
    for (std::size_t width = 1; width < bounds.size() - 1; width *= 2) {
      const auto merges =
          static_cast<std::int64_t>((bounds.size() - 1 + 2 * width - 1) / (2 * width));
#pragma omp for schedule(static)
      for (std::int64_t m = 0; m < merges; ++m) {
        const std::size_t lo = static_cast<std::size_t>(m) * 2 * width;
        const std::size_t mid = std::min(lo + width, bounds.size() - 1),
                          hi = std::min(lo + 2 * width, bounds.size() - 1);
        if (mid < hi)
          std::inplace_merge(keys.begin() + static_cast<std::ptrdiff_t>(bounds[lo]),
                             keys.begin() + static_cast<std::ptrdiff_t>(bounds[mid]),
                             keys.begin() + static_cast<std::ptrdiff_t>(bounds[hi]));
      }
    }
  }
  std::vector<std::uint32_t> order(p.size);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(p.size); ++i)
    order[static_cast<std::size_t>(i)] = keys[static_cast<std::size_t>(i)].second;
  return order;
}

}  // namespace sphield::solver
