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

void build_neighbour_list(const PointsView& p, std::size_t n_query, double radius,
                          NeighbourList& out) {
  if (!(radius > 0)) throw std::invalid_argument("neighbour search radius must be > 0");
  const Grid g = make_grid(p, radius);
  const std::int64_t ncell = g.cells();
  // Counting sort of points into cells (scratch arrays kept in `out` between builds).
  auto& cell_of = out.scratch_cell_of;
  auto& cell_start = out.scratch_cell_start;
  auto& sorted = out.scratch_sorted;
  cell_of.resize(p.size);
  cell_start.assign(static_cast<std::size_t>(ncell) + 1, 0);
  const auto npts = static_cast<std::int64_t>(p.size);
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
  const double r2 = radius * radius;
  const int dim = p.dim;
  const int zr = dim == 3 ? 1 : 0;
  // Coordinates in cell order: a cell's candidates are then contiguous in memory.
  {
    const double* xs[3] = {p.x, p.y, p.z};
    for (int d = 0; d < dim; ++d) {
      auto& s = out.scratch_sorted_x[d];
      s.resize(p.size);
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < npts; ++k)
        s[static_cast<std::size_t>(k)] = xs[d][sorted[static_cast<std::size_t>(k)]];
    }
  }
  const double* sx = out.scratch_sorted_x[0].data();
  const double* sy = out.scratch_sorted_x[1].data();
  const double* sz = dim == 3 ? out.scratch_sorted_x[2].data() : nullptr;

  // Appends i's neighbours to buffer[w ...] (growing it as needed) and returns the new end. The
  // candidates of a cell are tested branch-free: each is written, and the end advances past it
  // only if it is inside the radius (and not i itself).
  auto visit = [&](std::size_t i, std::vector<std::uint32_t>& buffer, std::size_t w) {
    const auto c = g.coords(p, i);
    const double xi = p.x[i], yi = p.y[i], zi = dim == 3 ? p.z[i] : 0.0;
    const auto self = static_cast<std::uint32_t>(i);
    for (int dz = -zr; dz <= zr; ++dz) {
      const std::int64_t cz = c[2] + dz;
      if (cz < 0 || cz >= g.n[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const std::int64_t cy = c[1] + dy;
        if (cy < 0 || cy >= g.n[1]) continue;
        // The three cells cx - 1 .. cx + 1 of a row are consecutive in the cell order.
        const std::int64_t cx0 = std::max<std::int64_t>(c[0] - 1, 0),
                           cx1 = std::min<std::int64_t>(c[0] + 1, g.n[0] - 1);
        const std::uint32_t k0 = cell_start[static_cast<std::size_t>(g.index({cx0, cy, cz}))];
        const std::uint32_t k1 = cell_start[static_cast<std::size_t>(g.index({cx1, cy, cz})) + 1];
        if (buffer.size() < w + (k1 - k0))
          buffer.resize(std::max<std::size_t>(2 * buffer.size(), w + (k1 - k0)));
        std::uint32_t* dst = buffer.data();
        if (dim == 3) {
          for (std::uint32_t k = k0; k < k1; ++k) {
            const double ddx = sx[k] - xi, ddy = sy[k] - yi, ddz = sz[k] - zi;
            const std::uint32_t j = sorted[k];
            dst[w] = j;
            w += static_cast<std::size_t>((ddx * ddx + ddy * ddy + ddz * ddz < r2) & (j != self));
          }
        } else {
          for (std::uint32_t k = k0; k < k1; ++k) {
            const double ddx = sx[k] - xi, ddy = sy[k] - yi;
            const std::uint32_t j = sorted[k];
            dst[w] = j;
            w += static_cast<std::size_t>((ddx * ddx + ddy * ddy < r2) & (j != self));
          }
        }
      }
    }
    return w;
  };

  out.radius = radius;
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
      used = visit(i, buffer, used);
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
