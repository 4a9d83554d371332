// Fragment finding: union-find over the links found with a cell list.
#include "postproc/fragments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "postproc/detail/cell_list.hpp"
#include "postproc/shield_frame.hpp"

namespace sphield::postproc {

namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::size_t> parent_;
  std::vector<std::size_t> size_;
};

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

Components link_components(const core::ParticleSet& ps, const std::vector<char>& broken,
                           const FragmentOptions& options) {
  const std::size_t n = ps.size();
  if (broken.size() != n) throw std::invalid_argument("link_components: broken mask size != N");
  const int dims = core::spatial_dimension(ps.dimension);
  const double f = options.link_factor;

  std::vector<std::size_t> linkable;
  std::vector<double> h_linkable;
  for (std::size_t i = 0; i < n; ++i) {
    if (!broken[i]) {
      linkable.push_back(i);
      h_linkable.push_back(ps.smoothing_length[i]);
    }
  }
  UnionFind uf(n);
  if (!linkable.empty()) {
    const double cell = std::max(f * median(h_linkable), std::numeric_limits<double>::min());
    const detail::CellList cells(ps.position, linkable, cell, dims);
    for (const auto i : linkable) {
      const double hi = ps.smoothing_length[i];
      cells.for_each_candidate(ps.position[i], f * hi, [&](std::size_t j) {
        if (j == i) return;
        if (!options.link_across_bodies && ps.body[j] != ps.body[i]) return;
        const double link = 0.5 * f * (hi + ps.smoothing_length[j]);
        if (cells.distance2(ps.position[i], ps.position[j]) < link * link) uf.unite(i, j);
      });
    }
  }

  // Labels by root, numbered in order of first particle.
  Components out;
  out.label.resize(n);
  std::vector<int> label_of_root(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = uf.find(i);
    if (label_of_root[r] < 0) label_of_root[r] = static_cast<int>(out.count++);
    out.label[i] = label_of_root[r];
  }
  return out;
}

Fragmentation find_fragments(const core::ParticleSet& ps, const std::vector<char>& broken,
                             const FragmentOptions& options) {
  const std::size_t n = ps.size();
  const int dims = core::spatial_dimension(ps.dimension);
  const Components components = link_components(ps, broken, options);
  const std::vector<int>& group = components.label;
  const std::size_t groups = components.count;

  int bodies = static_cast<int>(ps.body_names.size());
  for (const auto b : ps.body) bodies = std::max(bodies, b + 1);
  const double s = spacing_of(ps);
  const bool axisymmetric = ps.dimension == core::Dimension::axisymmetric;
  constexpr double inf = std::numeric_limits<double>::infinity();

  std::vector<Fragment> fragments(groups);
  std::vector<core::Vec3d> lo(groups, core::Vec3d{inf, inf, inf});
  std::vector<core::Vec3d> hi(groups, core::Vec3d{-inf, -inf, -inf});
  for (auto& fr : fragments)
    fr.mass_by_body_kg.assign(static_cast<std::size_t>(std::max(bodies, 1)), 0.0);
  std::vector<char> seen(groups, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto g = static_cast<std::size_t>(group[i]);
    Fragment& fr = fragments[g];
    if (!seen[g]) {
      seen[g] = 1;
      fr.first_particle = i;
    }
    ++fr.particles;
    const double m = ps.mass[i];
    fr.mass_kg += m;
    for (std::size_t d = 0; d < 3; ++d) {
      fr.centre_m[d] += m * ps.position[i][d];
      fr.velocity_m_s[d] += m * ps.velocity[i][d];
      lo[g][d] = std::min(lo[g][d], ps.position[i][d]);
      hi[g][d] = std::max(hi[g][d], ps.position[i][d]);
    }
    if (ps.body[i] >= 0) fr.mass_by_body_kg[static_cast<std::size_t>(ps.body[i])] += m;
  }
  for (std::size_t g = 0; g < groups; ++g) {
    Fragment& fr = fragments[g];
    if (fr.mass_kg > 0) {
      for (std::size_t d = 0; d < 3; ++d) {
        fr.centre_m[d] /= fr.mass_kg;
        fr.velocity_m_s[d] /= fr.mass_kg;
      }
    }
    fr.speed_m_s = std::sqrt(fr.velocity_m_s[0] * fr.velocity_m_s[0] +
                             fr.velocity_m_s[1] * fr.velocity_m_s[1] +
                             fr.velocity_m_s[2] * fr.velocity_m_s[2]);
    for (int d = 0; d < dims; ++d) {
      const auto ud = static_cast<std::size_t>(d);
      double extent = hi[g][ud] - lo[g][ud] + s;
      if (axisymmetric && ud == 0 && lo[g][0] < s) extent = 2.0 * hi[g][0] + s;
      fr.size_m = std::max(fr.size_m, extent);
    }
    fr.body =
        static_cast<int>(std::max_element(fr.mass_by_body_kg.begin(), fr.mass_by_body_kg.end()) -
                         fr.mass_by_body_kg.begin());
  }

  std::vector<std::size_t> order(fragments.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return fragments[a].mass_kg >
           fragments[b].mass_kg;  // groups are already in first-particle order
  });
  Fragmentation out;
  out.fragments.reserve(fragments.size());
  std::vector<int> id_of_group(fragments.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    id_of_group[order[k]] = static_cast<int>(k);
    out.fragments.push_back(std::move(fragments[order[k]]));
    out.fragments.back().id = static_cast<int>(k);
  }
  out.fragment_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.fragment_of[i] = id_of_group[static_cast<std::size_t>(group[i])];
  }
  return out;
}

}  // namespace sphield::postproc
