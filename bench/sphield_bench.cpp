// sphield-bench: particle-steps per second of the SPH core on fixed impact cases:
//   (a) 2-D planar Al disk, 10 mm, 3 km/s onto a 2 mm Al plate 60 mm wide, 0.1 mm spacing
//   (b) the same in 3-D (quarter model, sphere), 0.4 mm spacing
//   (c) the same axisymmetric, 0.1 mm spacing
// Prints particles, mean neighbours, steps, threads and particle-steps/s for 1 and 2 threads
// (--threads to choose), per wall-clock second and per CPU second.
// Runs --steps steps (default 100) after one warm-up step; --full runs each case to 5 us;
// --repeat N measures N times, alternating the thread counts, and prints the best of each.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "geometry/layout.hpp"
#include "solver/simulation.hpp"

using namespace sphield;

namespace {

core::Case bench_case(core::Dimension dim, double spacing, const std::string& materials) {
  core::Case c;
  c.name = "bench";
  c.dimension = dim;
  c.spacing_m = spacing;
  c.end_time_s = 5e-6;
  c.lattice = dim == core::Dimension::three_d ? core::Lattice::cubic : core::Lattice::square;
  c.symmetry = dim == core::Dimension::three_d ? core::Symmetry::quarter : core::Symmetry::none;
  c.materials_dir = materials;
  c.projectile.material = "Al6061-T6";
  c.projectile.shape = core::ProjectileShape::sphere;
  c.projectile.diameter_m = 10e-3;
  c.projectile.velocity_m_s = 3000;
  c.projectile.standoff_m = spacing;
  core::Layer plate;
  plate.name = "plate";
  plate.material = "Al6061-T6";
  plate.thickness_m = 2e-3;
  plate.width_m = 60e-3;
  c.layers.push_back(plate);
  c.solver.material_model = "elastic_plastic";
  return c;
}

struct Measurement {
  std::uint64_t steps = 0, rebuilds = 0;
  double rate = 0, rate_cpu = 0, neighbours = 0;
  std::size_t particles = 0;
};

/// FNV-1a over the bits of every coordinate and velocity, in particle-id order.
std::uint64_t state_checksum(const solver::Simulation& sim) {
  const auto snap = sim.snapshot();
  std::uint64_t hash = 1469598103934665603ULL;
  auto mix = [&](double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    hash = (hash ^ bits) * 1099511628211ULL;
  };
  for (std::size_t i = 0; i < snap.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      mix(snap.position[i][static_cast<std::size_t>(d)]);
      mix(snap.velocity[i][static_cast<std::size_t>(d)]);
    }
  return hash;
}

/// One measurement: a fresh run of the case on `threads` threads, `steps` steps (or to the end
/// time with full) after a warm-up step; the checksum line when asked.
Measurement measure(const core::Case& c, const core::ParticleSet& layout, const char* name,
                    int threads, int steps, bool full, bool checksum) {
  omp_set_num_threads(threads);
  solver::Simulation sim(c, layout);
  sim.step();  // warm-up (first neighbour build, page faults)
  const auto rebuilds0 = sim.neighbour_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  std::uint64_t n = 0;
  while (full ? sim.time() < c.end_time_s : n < static_cast<std::uint64_t>(steps)) {
    sim.step();
    ++n;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  Measurement m;
  m.steps = n;
  m.rebuilds = sim.neighbour_rebuilds() - rebuilds0;
  m.rate = static_cast<double>(n) * static_cast<double>(sim.size()) / wall;
  m.rate_cpu = static_cast<double>(n) * static_cast<double>(sim.size()) / cpu;
  m.neighbours = sim.mean_neighbours();
  m.particles = sim.size();
  if (checksum) {
    std::printf("%-24s checksum %016llx (%d threads, t = %.6e s)\n", name,
                static_cast<unsigned long long>(state_checksum(sim)), threads, sim.time());
  }
  return m;
}

/// The best of the repeats per thread count (by wall-clock rate); the speed-up is best over
/// best.
void print_rows(const char* name, const std::vector<int>& thread_counts,
                const std::vector<Measurement>& best) {
  double rate1 = 0;
  for (std::size_t t = 0; t < thread_counts.size(); ++t) {
    const auto& m = best[t];
    if (thread_counts[t] == 1) rate1 = m.rate;
    char speedup[32] = "";
    if (thread_counts[t] > 1 && rate1 > 0)
      std::snprintf(speedup, sizeof speedup, " (x%.2f)", m.rate / rate1);
    std::printf("%-24s %9zu %8.1f %7llu %8llu %7d %14.3e %14.3e%s\n", name, m.particles,
                m.neighbours, static_cast<unsigned long long>(m.steps),
                static_cast<unsigned long long>(m.rebuilds), thread_counts[t], m.rate, m.rate_cpu,
                speedup);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphield-bench: SPH core throughput (particle-steps per second) on fixed cases"};
  int steps = 100;
  bool full = false;
  bool checksum = false;
  std::string materials = SPHIELD_SOURCE_MATERIALS;
  std::string only;
  std::vector<int> thread_counts{1, 2};
  int repeat = 1;
  app.add_option("--steps", steps, "steps per measurement (default 100)");
  app.add_option("--repeat", repeat,
                 "measure each thread count this many times, alternating, and print the best "
                 "(a shared machine's figures vary from run to run; default 1)")
      ->check(CLI::Range(1, 100));
  app.add_flag("--full", full, "run each case to 5 us instead");
  app.add_option("--materials", materials, "materials folder");
  app.add_option("--case", only, "a, b or c (default: all)")->check(CLI::IsMember({"a", "b", "c"}));
  app.add_option("--threads", thread_counts, "thread counts to measure (default: 1 2)");
  app.add_flag("--checksum", checksum,
               "also print a hash of the final positions and velocities (a speed change that "
               "must not alter the arithmetic leaves it unchanged)");
  CLI11_PARSE(app, argc, argv);
  struct Spec {
    const char* name;
    core::Dimension dim;
    double spacing;
  };
  const Spec specs[] = {{"a: planar 0.1 mm", core::Dimension::planar, 1e-4},
                        {"b: 3d quarter 0.4 mm", core::Dimension::three_d, 4e-4},
                        {"c: axisymmetric 0.1 mm", core::Dimension::axisymmetric, 1e-4}};
  // p-steps/s is wall-clock throughput; per CPU-s divides by the process CPU time instead (the
  // figure to compare on a loaded machine; equal to wall-clock for one thread on an idle one).
  std::printf("pair passes: %s\n",
              solver::Simulation::fma_passes_available()
                  ? "AVX2 + FMA build (SPHIELD_ISA=baseline for the baseline x86-64 one)"
                  : "baseline x86-64 build");
  std::printf("%-24s %9s %8s %7s %8s %7s %14s %14s\n", "case", "particles", "nbrs", "steps",
              "rebuilds", "threads", "p-steps/s", "per CPU-s");
  for (const auto& s : specs) {
    if (!only.empty() && only[0] != s.name[0]) continue;
    const auto c = bench_case(s.dim, s.spacing, materials);
    const auto layout = geometry::generate_layout(c);
    std::vector<Measurement> best(thread_counts.size());
    for (int r = 0; r < repeat; ++r) {
      for (std::size_t t = 0; t < thread_counts.size(); ++t) {
        const Measurement m =
            measure(c, layout, s.name, thread_counts[t], steps, full, checksum && r == 0);
        if (m.rate > best[t].rate) best[t] = m;
      }
    }
    print_rows(s.name, thread_counts, best);
  }
  return 0;
}
