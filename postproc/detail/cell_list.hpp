#pragma once
// A cell list over a subset of particles, for the fixed-radius searches of fragment linking:
// building is O(N) (a counting sort), a query visits the cells overlapping a ball, so a pass over
// all particles costs O(N) at bounded density. Cells are cubes of a given edge in the first
// `dims` coordinates (2 in planar/axisymmetric runs, 3 in 3-D). The cells are a dense array over
// the members' bounding box when that holds at most 4 cells per member (the usual case), else
// a hash map of the occupied cells (debris flown far apart); hash collisions only add
// candidates, never lose them.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/particle_set.hpp"

namespace sphield::postproc::detail {

class CellList {
 public:
  CellList(const std::vector<core::Vec3d>& positions, const std::vector<std::size_t>& members,
           double cell_size, int dims)
      : positions_(positions), cell_(cell_size), dims_(dims) {
    if (members.empty()) return;
    std::vector<std::array<std::int64_t, 3>> index(members.size());
    lo_ = cell_index(positions_[members[0]]);
    std::array<std::int64_t, 3> hi = lo_;
    for (std::size_t k = 0; k < members.size(); ++k) {
      index[k] = cell_index(positions_[members[k]]);
      for (std::size_t d = 0; d < 3; ++d) {
        lo_[d] = std::min(lo_[d], index[k][d]);
        hi[d] = std::max(hi[d], index[k][d]);
      }
    }
    double cells = 1;
    for (std::size_t d = 0; d < 3; ++d) {
      n_[d] = hi[d] - lo_[d] + 1;
      cells *= static_cast<double>(n_[d]);
    }
    dense_ = cells <= 4.0 * static_cast<double>(members.size()) + 1024.0;
    std::vector<std::uint64_t> keys(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) {
      keys[k] = dense_ ? static_cast<std::uint64_t>(dense_index(index[k])) : hash_key(index[k]);
    }
    sorted_.resize(members.size());
    if (dense_) {
      start_.assign(static_cast<std::size_t>(cells) + 1, 0);
      for (const auto key : keys) ++start_[key + 1];
      for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
      std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
      for (std::size_t k = 0; k < members.size(); ++k) sorted_[fill[keys[k]]++] = members[k];
    } else {
      std::vector<std::size_t> order(members.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
      for (std::size_t k = 0; k < order.size(); ++k) {
        sorted_[k] = members[order[k]];
        auto [it, inserted] = ranges_.try_emplace(keys[order[k]], k, k + 1);
        if (!inserted) it->second.second = k + 1;
      }
    }
  }

  /// Calls visit(j) for every member j in the cells that overlap the ball of `radius` around x
  /// (a superset of the members within radius; the caller tests the distance).
  template <class Visit>
  void for_each_candidate(const core::Vec3d& x, double radius, Visit&& visit) const {
    if (sorted_.empty()) return;
    std::array<std::int64_t, 3> lo{0, 0, 0};
    std::array<std::int64_t, 3> hi{0, 0, 0};
    for (int d = 0; d < dims_; ++d) {
      const auto ud = static_cast<std::size_t>(d);
      lo[ud] = static_cast<std::int64_t>(std::floor((x[ud] - radius) / cell_));
      hi[ud] = static_cast<std::int64_t>(std::floor((x[ud] + radius) / cell_));
      if (dense_) {
        lo[ud] = std::max(lo[ud], lo_[ud]);
        hi[ud] = std::min(hi[ud], lo_[ud] + n_[ud] - 1);
      }
    }
    std::array<std::int64_t, 3> c{0, 0, 0};
    for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2]) {
      for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1]) {
        for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) {
          std::size_t begin = 0;
          std::size_t end = 0;
          if (dense_) {
            const auto k = static_cast<std::size_t>(dense_index(c));
            begin = start_[k];
            end = start_[k + 1];
          } else {
            const auto it = ranges_.find(hash_key(c));
            if (it == ranges_.end()) continue;
            begin = it->second.first;
            end = it->second.second;
          }
          for (std::size_t k = begin; k < end; ++k) visit(sorted_[k]);
        }
      }
    }
  }

  /// Squared distance in the list's dimensions.
  [[nodiscard]] double distance2(const core::Vec3d& a, const core::Vec3d& b) const {
    double d2 = 0;
    for (int d = 0; d < dims_; ++d) {
      const double dx = a[static_cast<std::size_t>(d)] - b[static_cast<std::size_t>(d)];
      d2 += dx * dx;
    }
    return d2;
  }

 private:
  [[nodiscard]] std::array<std::int64_t, 3> cell_index(const core::Vec3d& x) const {
    std::array<std::int64_t, 3> c{0, 0, 0};
    for (int d = 0; d < dims_; ++d) {
      const auto ud = static_cast<std::size_t>(d);
      c[ud] = static_cast<std::int64_t>(std::floor(x[ud] / cell_));
    }
    return c;
  }
  [[nodiscard]] std::int64_t dense_index(const std::array<std::int64_t, 3>& c) const {
    return ((c[2] - lo_[2]) * n_[1] + (c[1] - lo_[1])) * n_[0] + (c[0] - lo_[0]);
  }
  static std::uint64_t hash_key(const std::array<std::int64_t, 3>& c) {
    // Large odd multipliers (from splitmix64/Murmur3): distinct small cells map apart.
    auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v); };
    return u(c[0]) * 0x9E3779B97F4A7C15ULL ^ u(c[1]) * 0xC2B2AE3D27D4EB4FULL ^
           u(c[2]) * 0x165667B19E3779F9ULL;
  }

  const std::vector<core::Vec3d>& positions_;
  double cell_;
  int dims_;
  bool dense_ = true;
  std::array<std::int64_t, 3> lo_{0, 0, 0};
  std::array<std::int64_t, 3> n_{1, 1, 1};
  std::vector<std::size_t> sorted_;
  std::vector<std::size_t>
      start_;  // dense: members of cell c are sorted_[start_[c] .. start_[c+1])
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> ranges_;  // sparse
};

}  // namespace sphield::postproc::detail
