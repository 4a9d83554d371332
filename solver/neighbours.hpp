#pragma once
// O(N) neighbour search, stored as a full (both-direction) CSR list. Each point i has a reach
// R_i, and the pair (i, j) is listed when |x_i - x_j| < R_i + R_j: a particle's list reaches as
// far as its own support and its partner's need, so a few debris particles whose smoothing length
// has grown do not lengthen every other particle's list. Points are binned into a uniform cell
// grid of edge 2 x (the median reach); i's candidates are the cells of the box
// x_i +- (R_i + the largest reach among the cells around i's), usually the 3^d cells around it.
// Every particle's neighbours come out in a fixed order (by cell, then index), so sums over them
// are independent of the thread count. morton_order() sorts particles along a Z-order
// space-filling curve of a grid for memory locality.
#include <cstdint>
#include <vector>

namespace sphield::solver {

struct NeighbourList {
  std::vector<std::uint32_t> offsets;  // size n_query + 1
  std::vector<std::uint32_t> indices;  // neighbours of i: indices[offsets[i] .. offsets[i+1])
  double radius = 0;                   // the largest pair radius R_i + R_j of the build
  // Work arrays of build_neighbour_list(), kept so that rebuilds do not allocate.
  std::vector<std::int64_t> scratch_cell_of;
  std::vector<std::uint32_t> scratch_cell_start, scratch_sorted, scratch_fill;
  std::vector<double>
      scratch_sorted_x[3];  // coordinates in cell order (the candidate loops stream them)
  std::vector<double> scratch_sorted_reach, scratch_cell_reach, scratch_cell_reach_tmp;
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

/// Neighbours j != i with |x_i - x_j| < reach[i] + reach[j], for query particles i < n_query
/// among all points (reach: one value > 0 per point).
/// eq (20): the particle sums run over these candidates only, the kernel having compact support
/// (W = 0 for |x_ij| >= 2 h_ij, eq (17)'s first requirement, h_ij = (h_i + h_j) / 2):
/// reach_i = h_i (1 + skin) lists every pair within it with a skin.
/// skip (optional, one flag per query particle): a flagged particle gets an empty list (the
/// others' lists are the same with or without it: solver.skip_resting_bodies).
void build_neighbour_list(const PointsView& points, std::size_t n_query, const double* reach,
                          NeighbourList& out, const std::uint8_t* skip = nullptr);

/// The same with one radius for every pair (reach = radius / 2 for every point).
void build_neighbour_list(const PointsView& points, std::size_t n_query, double radius,
                          NeighbourList& out);

/// Brute force O(N^2) references, same ordering contract not guaranteed (sorted by index).
void build_neighbour_list_brute_force(const PointsView& points, std::size_t n_query, double radius,
                                      NeighbourList& out);
void build_neighbour_list_brute_force(const PointsView& points, std::size_t n_query,
                                      const double* reach, NeighbourList& out);

/// Permutation (new -> old index) ordering points along a Morton curve of cells of size cell;
/// ties broken by index, so the order is deterministic.
[[nodiscard]] std::vector<std::uint32_t> morton_order(const PointsView& points, double cell);

}  // namespace sphield::solver
