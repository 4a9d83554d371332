// The cell-list neighbour search equals brute force on random and lattice point sets.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "solver/neighbours.hpp"

using namespace sphield::solver;

namespace {

void compare(int dim, const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<double>& z, std::size_t nq, double radius) {
  PointsView p{dim, x.data(), y.data(), dim == 3 ? z.data() : nullptr, x.size()};
  NeighbourList fast, slow;
  build_neighbour_list(p, nq, radius, fast);
  build_neighbour_list_brute_force(p, nq, radius, slow);
  REQUIRE(fast.offsets == slow.offsets);
  // The same neighbour set per particle (the cell list orders by cell, then index; brute
  // force by index).
  std::vector<std::uint32_t> sorted = fast.indices;
  for (std::size_t i = 0; i < nq; ++i) {
    std::sort(sorted.begin() + fast.offsets[i], sorted.begin() + fast.offsets[i + 1]);
  }
  REQUIRE(sorted == slow.indices);
  // Deterministic: a second build gives the identical list, order included.
  NeighbourList again;
  build_neighbour_list(p, nq, radius, again);
  REQUIRE(again.indices == fast.indices);
}

}  // namespace

TEST_CASE("neighbour search equals brute force on random sets", "[unit][neighbours]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {2, 3}) {
    for (std::size_t n : {1u, 10u, 500u, 3000u}) {
      std::vector<double> x(n), y(n), z(n);
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = u(rng);
        y[i] = 3 * u(rng);
        z[i] = u(rng);
      }
      compare(dim, x, y, z, n, 0.15);
      compare(dim, x, y, z, n / 2, 0.4);  // query subset (ghosts are candidates only)
    }
  }
}

TEST_CASE("neighbour search equals brute force on lattices (points on cell edges)",
          "[unit][neighbours]") {
  std::vector<double> x, y, z;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 5; ++k) {
        x.push_back(0.1 * i);
        y.push_back(0.1 * j);
        z.push_back(0.1 * k);
      }
  compare(3, x, y, z, x.size(), 0.2000001);
  compare(2, x, y, z, x.size(), 0.26);
}

TEST_CASE("sparse clouds keep the grid O(N)", "[unit][neighbours]") {
  // Two clusters 1e6 radii apart: the grid coarsens instead of allocating 1e12 cells.
  std::vector<double> x{0, 0.01, 1e4, 1e4 + 0.01}, y{0, 0, 0, 0}, z{0, 0, 0, 0};
  compare(3, x, y, z, 4, 0.02);
}

TEST_CASE("Morton order is a permutation and deterministic", "[unit][neighbours]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(1000), y(1000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = u(rng);
    y[i] = u(rng);
  }
  PointsView p{2, x.data(), y.data(), nullptr, x.size()};
  const auto a = morton_order(p, 0.05), b = morton_order(p, 0.05);
  CHECK(a == b);
  auto sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == i);
}
