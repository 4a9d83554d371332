// The verdict over a run's snapshots: cadence independence, transitions, post.json keys, the
// damage map.
#include <algorithm>
#include <catch2/catch.hpp>

#include "postproc/damage_map.hpp"
#include "postproc/post_report.hpp"
#include "postproc/run_analysis.hpp"
#include "sequence.hpp"

using namespace sphield::postproc;
using namespace sphield::postproc::testing;

namespace {

constexpr double s = 1e-3;

struct Analysed {
  std::vector<SnapshotAnalysis> snapshots;
  RunVerdict verdict;
};

Analysed analyse(Dimension d, const SequenceSpec& spec, const std::vector<int>& which) {
  const auto frame = frame_from_particles(make_snapshot(d, spec, 0));
  Analysed a;
  for (const int k : which) {
    a.snapshots.push_back(analyse_snapshot(make_snapshot(d, spec, k), frame, PostOptions{}));
    a.snapshots.back().source = std::to_string(k);
  }
  a.verdict = combine_snapshots(a.snapshots, frame);
  return a;
}

std::vector<int> every(int step, int n) {
  std::vector<int> k;
  for (int i = 0; i < n; i += step) k.push_back(i);
  if (k.back() != n - 1) k.push_back(n - 1);
  return k;
}

}  // namespace

TEST_CASE("the verdict does not depend on the snapshot cadence", "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric}) {
    INFO(sphield::core::to_string(d));
    const SequenceSpec spec;
    const auto full = analyse(d, spec, every(1, spec.snapshots));
    REQUIRE(full.verdict.failure_mode == FailureMode::perforation);
    CHECK(full.verdict.failed);
    CHECK(full.verdict.rear_wall.hole_diameter_m == Approx(8 * s).epsilon(1e-12));
    REQUIRE(full.verdict.failure_snapshot);
    CHECK(*full.verdict.failure_snapshot == 7);
    CHECK(full.snapshots[6].rear_wall().mode == FailureMode::none);
    for (const int step : {2, 3, 4, 5, 12}) {
      INFO("every " << step << " snapshots");
      const auto sub = analyse(d, spec, every(step, spec.snapshots));
      CHECK(sub.verdict.failure_mode == full.verdict.failure_mode);
      CHECK(sub.verdict.rear_wall.hole_diameter_m == full.verdict.rear_wall.hole_diameter_m);
      CHECK(sub.verdict.rear_wall.failed_fraction == full.verdict.rear_wall.failed_fraction);
      // The bulge peaks at 8 us and stays: any cadence that includes the end sees it.
      CHECK(sub.verdict.rear_wall.max_deflection_m ==
            Approx(full.verdict.rear_wall.max_deflection_m).epsilon(1e-12));
      // The first failure is seen within one (subsampled) interval of the true one.
      const double t_full = full.snapshots[*full.verdict.failure_snapshot].time_s;
      const double t_sub = sub.snapshots[*sub.verdict.failure_snapshot].time_s;
      CHECK(t_sub >= t_full);
      CHECK(t_sub - t_full <= step * 1e-6 + 1e-15);
    }
  }
}

TEST_CASE("failure visible only at the last snapshot still counts", "[unit]") {
  SequenceSpec spec;
  spec.hole_from = 12;
  const auto sub = analyse(Dimension::axisymmetric, spec, {0, 5, 10, 12});
  CHECK(sub.verdict.failure_mode == FailureMode::perforation);
  CHECK(*sub.verdict.failure_snapshot == 3);
  spec.hole_from = -1;
  const auto none = analyse(Dimension::axisymmetric, spec, every(1, spec.snapshots));
  CHECK(none.verdict.failure_mode == FailureMode::none);
  CHECK_FALSE(none.verdict.failed);
  CHECK_FALSE(none.verdict.failure_snapshot);
  CHECK(none.verdict.rear_wall.max_deflection_m == Approx(2 * s * (1 - 0.25 / 225)).epsilon(1e-12));
}

TEST_CASE("spall then perforation: the worst mode wins, spall mass is kept", "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric}) {
    SequenceSpec spec;
    spec.spall_from = 4;
    spec.hole_from = -1;
    const auto spall = analyse(d, spec, every(1, spec.snapshots));
    CHECK(spall.verdict.failure_mode == FailureMode::detached_spall);
    CHECK(spall.verdict.failed);  // the ballistic-limit criterion counts detached spall
    CHECK(spall.verdict.rear_wall.spall_mass_kg > 0.0);
    const auto spall_sub = analyse(d, spec, every(4, spec.snapshots));
    CHECK(spall_sub.verdict.failure_mode == FailureMode::detached_spall);
    CHECK(spall_sub.verdict.rear_wall.spall_mass_kg == spall.verdict.rear_wall.spall_mass_kg);
    spec.hole_from = 9;
    const auto both = analyse(d, spec, every(1, spec.snapshots));
    CHECK(both.verdict.failure_mode == FailureMode::perforation);
    CHECK(both.verdict.rear_wall.spall_mass_kg == spall.verdict.rear_wall.spall_mass_kg);
  }
}

TEST_CASE("the debris cloud reference is the last free-flight snapshot", "[unit]") {
  const auto a = analyse(Dimension::planar, SequenceSpec{}, every(1, 13));
  // The fastest debris particle (3 s + 4000 m/s t) reaches the wall's front face (12 s) at
  // 2.25 us: the reference is the 2 us snapshot, where all five are past the bumper.
  CHECK(a.verdict.debris_reference == 2);
  const auto& d = a.snapshots[2].debris;
  CHECK(d.particles == 5);
  CHECK(d.leading_edge_velocity_m_s == 4000.0);
  CHECK(d.radial_velocity_m_s == 400.0);
  CHECK(a.verdict.peak_debris_mass_at_rear_wall_kg ==
        Approx(d.mass_kg).epsilon(1e-14));  // all five arrive
}

TEST_CASE("post.json carries the keys of docs/outputs.md", "[unit]") {
  const auto frame = frame_from_particles(make_snapshot(Dimension::axisymmetric, {}, 0));
  const auto a = analyse(Dimension::axisymmetric, SequenceSpec{}, every(1, 13));
  const auto j =
      post_json(a.verdict, a.snapshots, frame, PostOptions{}, RunInfo{"test", {}, "completed"});
  CHECK(j.at("perforated").is_boolean());
  CHECK(j.at("perforated").get<bool>());
  CHECK(j.at("failure_mode").get<std::string>() == "perforation");
  for (const char* key :
       {"failed_fraction", "hole_diameter_m", "spall_mass_kg", "max_deflection_m"}) {
    INFO(key);
    CHECK(j.at("rear_wall").at(key).is_number());
  }
  CHECK(j.at("rear_wall").at("hole_diameter_m").get<double>() == Approx(8 * s).epsilon(1e-12));
  for (const char* key : {"mass_kg", "fragments", "leading_edge_velocity_m_s",
                          "radial_velocity_m_s", "half_angle_deg"}) {
    INFO(key);
    CHECK(j.at("debris_cloud").at(key).is_number());
  }
  CHECK(j.at("debris_cloud").at("fragments").is_number_integer());
  CHECK(j.at("time_series").size() == 13);
  CHECK(j.at("time_series").at(7).at("failure_mode") == "perforation");
  CHECK(j.at("time_series").at(6).at("failure_mode") == "none");
  CHECK(j.at("thresholds").at("link_factor").get<double>() == 1.2);
  CHECK(j.at("snapshots") == 13);
  CHECK(j.at("layers").size() == 2);
  CHECK(j.at("failure_time_s").get<double>() == Approx(7e-6).epsilon(1e-12));
  CHECK(j.at("solver_status") == "completed");
  CHECK(j.at("sphield_version") == "test");
  CHECK(j.at("git_revision") == sphield::core::git_revision());
}

TEST_CASE("RunInfo carries this build's version and git revision by default", "[unit]") {
  const RunInfo info;
  CHECK(info.version == SPHIELD_VERSION);
  CHECK(info.version == sphield::core::sphield_version());
  CHECK(info.git_revision == sphield::core::git_revision());
  CHECK_FALSE(info.git_revision.empty());  // "unknown" outside a git checkout, never empty
}

TEST_CASE("the damage map bins the rear wall's failure by lateral position", "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric}) {
    INFO(sphield::core::to_string(d));
    auto p = make_snapshot(d, {13, 0, -1}, 0);
    const auto frame = frame_from_particles(p);
    // Also damage (not failure) of 0.5 in the ring 4 s .. 5 s.
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double lat = lateral_distance(d, p.position[i]);
      if (p.body[i] == 2 && lat > 4 * s && lat < 5 * s) set_scalar(p, "volume_damage", i, 0.5);
    }
    const auto bins = damage_map(p, frame, frame.rear_wall_index(), 0.9);
    REQUIRE(bins.size() == (d == Dimension::planar ? 40u : 20u));
    for (const auto& b : bins) {
      const double mid = 0.5 * (b.lateral_min_m + b.lateral_max_m);
      INFO("bin at " << mid / s << " s");
      CHECK(b.particles == 4);
      const bool hole = std::abs(mid) < 4 * s;
      CHECK(b.failed_fraction == (hole ? 1.0 : 0.0));
      CHECK(b.damaged_fraction == (hole ? 1.0 : 0.0));
      const bool ring = std::abs(mid) > 4 * s && std::abs(mid) < 5 * s;
      CHECK(b.mean_damage == Approx(hole ? 1.0 : ring ? 0.5 : 0.0).margin(1e-15));
    }
    const auto csv = damage_map_csv(bins);
    CHECK(csv.rfind("lateral_min_m,lateral_max_m,particles,mass_kg,failed_fraction", 0) == 0);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == static_cast<long>(bins.size() + 1));
  }
}
