#pragma once
// O(N) neighbour search: particles binned into a uniform cell grid of edge >= the search
// radius, candidates taken from the 3^d surrounding cells, stored as a full (both-direction)
// CSR list. Every particle's neighbours come out in a fixed order (by cell, then index), so
// sums over them are independent of the thread count. morton_order() sorts particles along a
// Z-order space-filling curve of that grid for memory locality.
#include <cstdint>
#include <vector>

namespace sphield::solver {

struct NeighbourList {
  std::vector<std::uint32_t> offsets;  // size n_query + 1
  std::vector<std::uint32_t> indices;  // neighbours of i: indices[offsets[i] .. offsets[i+1])
  double radius = 0;
  // Work arrays of build_neighbour_list(), kept so that rebuilds do not allocate.
  std::vector<std::int64_t> scratch_cell_of;
  std::vector<std::uint32_t> scratch_cell_start, scratch_sorted, scratch_fill;
  std::vector<double>
      scratch_sorted_x[3];  // coordinates in cell order (the candidate loops stream them)
  std::vector<std::vector<std::uint32_t>> scratch_thread;  // one list buffer per thread
  [[nodiscard]] std::size_t count(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
};

struct PointsView {
  int dim = 2;
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;  // may be null in 2-D
  std::size_t size = 0;
};

/// Neighbours j != i with |x_i - x_j| < radius, for query particles i < n_query among all points.
/// eq (20): the particle sums run over these candidates only, the kernel having compact support
/// (W = 0 for |x - x'| >= 2h, eq (17)'s first requirement): radius = 2 h_max (1 + skin).
void build_neighbour_list(const PointsView& points, std::size_t n_query, double radius,
                          NeighbourList& out);

/// Brute force O(N^2) reference, same ordering contract not guaranteed (sorted by index).
void build_neighbour_list_brute_force(const PointsView& points, std::size_t n_query, double radius,
                                      NeighbourList& out);

/// Permutation (new -> old index) ordering points along a Morton curve of cells of size cell;
/// ties broken by index, so the order is deterministic.
[[nodiscard]] std::vector<std::uint32_t> morton_order(const PointsView& points, double cell);

}  // namespace sphield::solver
