// The ballistic-limit search on mock perforation functions with a known threshold d_c(v):
// perforated iff d >= d_c(v). The expected number of rounds follows from the geometric split:
// each bisection round takes the bracket ratio U/L to its (n+1)-th root.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "studies/ballistic_search.hpp"

namespace st = sphield::studies;

namespace {

/// Known threshold curve: 3 mm at 5 km/s, rising quadratically away from it.
double threshold(double v_m_s) {
  const double x = v_m_s / 1000.0 - 5.0;
  return 3e-3 * (1.0 + 0.1 * x * x);
}

st::Verdict monotonic(double d, double v, double /*angle*/) {
  return d >= threshold(v) ? st::Verdict::perforated : st::Verdict::not_perforated;
}

/// Rounds to converge for a threshold inside the initial bracket [0.7, 1.4] d0, computed
/// independently of the library: round 0 leaves a bracket of ratio 2 (n = 1 needs a second
/// round for the upper end) or 2^(1/(n-1)); each bisection round takes ln(ratio) to ln/(n+1);
/// converged when (U - L)/sqrt(UL) <= tol, i.e. sqrt(r) - 1/sqrt(r) <= tol.
int expected_rounds(double start_ratio, int start_rounds, int n, double tol) {
  double r = start_ratio;
  int rounds = start_rounds;
  while (std::sqrt(r) - 1.0 / std::sqrt(r) > tol) {
    r = std::pow(r, 1.0 / (n + 1));
    ++rounds;
  }
  return rounds;
}

void check_converged_on_threshold(const st::BallisticLimitSearch& s, double dc, double tol) {
  REQUIRE(s.status() == st::SearchStatus::converged);
  const st::Bracket b = s.bracket();
  REQUIRE(b.closed());
  CHECK(*b.lower_m < dc);
  CHECK(*b.upper_m >= dc);
  CHECK(*b.relative_width() <= tol);
  CHECK(std::abs(*b.critical_diameter_m() - dc) / dc <= tol);
  CHECK(s.inversions().empty());
}

}  // namespace

TEST_CASE("search with 1 worker converges on a threshold inside the BLE bracket",
          "[unit][search]") {
  st::SearchSettings set;
  set.relative_tolerance = 0.05;
  set.diameters_per_round = 1;
  for (double v : {2000.0, 5000.0, 7000.0}) {
    const double dc = threshold(v);
    const double d0 = dc / 1.1;  // the BLE is 10 % low: d_c lies in [0.7, 1.4] d0
    const st::BallisticLimitSearch s = st::run_search(set, d0, v, 0.0, monotonic);
    check_converged_on_threshold(s, dc, set.relative_tolerance);
    // 2 rounds for the two ends, then ln 2 / 2^k <= ln 1.05127: k = 4.
    CHECK(expected_rounds(2.0, 2, 1, 0.05) == 6);
    CHECK(s.rounds() == 6);
    CHECK(s.runs().size() == 6);
  }
}

TEST_CASE("search with N workers evaluates N diameters per round", "[unit][search]") {
  for (int n : {2, 3, 4, 8}) {
    for (double tol : {0.05, 0.01}) {
      INFO("n = " << n << ", tol = " << tol);
      st::SearchSettings set;
      set.relative_tolerance = tol;
      set.diameters_per_round = n;
      const double v = 6000.0;
      const double dc = threshold(v);
      const st::BallisticLimitSearch s = st::run_search(set, dc * 0.93, v, 0.0, monotonic);
      check_converged_on_threshold(s, dc, tol);
      const int expected = expected_rounds(std::pow(2.0, 1.0 / (n - 1)), 1, n, tol);
      CHECK(s.rounds() == expected);
      CHECK(static_cast<int>(s.runs().size()) == n * expected);
      for (int r = 0; r < s.rounds(); ++r) {
        CHECK(std::count_if(s.runs().begin(), s.runs().end(),
                            [&](const st::SearchRun& run) { return run.round == r; }) == n);
      }
    }
  }
  // A concrete count: n = 4, tol 0.05: round 0 leaves ratio 2^(1/3) = 1.26, one bisection
  // round takes it to 1.26^(1/5) = 1.047 < 1.0513.
  CHECK(expected_rounds(std::pow(2.0, 1.0 / 3.0), 1, 4, 0.05) == 2);
}

TEST_CASE("search widens geometrically when the BLE bracket misses the threshold",
          "[unit][search]") {
  st::SearchSettings set;
  set.diameters_per_round = 1;
  const double v = 5000.0;
  const double dc = threshold(v);

  SECTION("threshold far above: widen up by the widening factor") {
    st::BallisticLimitSearch s(set, dc / 3.0);  // d0 = dc / 3
    const double d0 = dc / 3.0;
    auto r = s.next_round();
    REQUIRE(r.size() == 1);
    CHECK(r[0] == Approx(0.7 * d0).epsilon(1e-5));
    s.record(r[0], st::Verdict::not_perforated);
    r = s.next_round();
    CHECK(r[0] == Approx(1.4 * d0).epsilon(1e-5));
    s.record(r[0], st::Verdict::not_perforated);
    r = s.next_round();
    CHECK(r[0] == Approx(2.8 * d0).epsilon(1e-5));  // 1.4 d0 * w, w = 2
    s.record(r[0], st::Verdict::not_perforated);
    r = s.next_round();
    CHECK(r[0] == Approx(5.6 * d0).epsilon(1e-5));
    s.record(r[0], st::Verdict::perforated);
    CHECK(s.bracket().closed());
    CHECK(*s.bracket().lower_m == Approx(2.8 * d0).epsilon(1e-5));
    // Whole search: 4 bracketing rounds + 4 bisection rounds (ratio 2).
    const st::BallisticLimitSearch full = st::run_search(set, d0, v, 0.0, monotonic);
    check_converged_on_threshold(full, dc, set.relative_tolerance);
    CHECK(full.rounds() == expected_rounds(2.0, 4, 1, 0.05));
    CHECK(full.rounds() == 8);
  }

  SECTION("threshold far below: widen down") {
    const double d0 = dc / 0.2;
    const st::BallisticLimitSearch full = st::run_search(set, d0, v, 0.0, monotonic);
    check_converged_on_threshold(full, dc, set.relative_tolerance);
    // 0.7 P, 0.35 P, 0.175 NP -> ratio 2 after 3 rounds, 4 bisection rounds.
    CHECK(full.rounds() == 7);
    CHECK(full.runs()[1].diameter_m == Approx(0.35 * d0).epsilon(1e-5));
  }

  SECTION("N workers widen with N diameters d w^k") {
    set.diameters_per_round = 3;
    const double d0 = dc / 5.0;
    st::BallisticLimitSearch s(set, d0);
    auto r = s.next_round();
    REQUIRE(r.size() == 3);
    for (double d : r) s.record(d, monotonic(d, v, 0));
    r = s.next_round();
    REQUIRE(r.size() == 3);
    CHECK(r[0] == Approx(2.8 * d0).epsilon(1e-5));
    CHECK(r[1] == Approx(5.6 * d0).epsilon(1e-5));
    CHECK(r[2] == Approx(11.2 * d0).epsilon(1e-5));
  }
}

TEST_CASE("search reports non-monotonic outcomes and keeps the conservative bracket",
          "[unit][search]") {
  // Perforates above d_c except in a band [1.3 d_c, 1.5 d_c] where it holds.
  const double v = 5000.0;
  const double dc = threshold(v);
  auto weird = [&](double d, double, double) {
    if (d >= 1.3 * dc && d <= 1.5 * dc) return st::Verdict::not_perforated;
    return d >= dc ? st::Verdict::perforated : st::Verdict::not_perforated;
  };
  st::SearchSettings set;
  set.diameters_per_round = 4;
  // d0 = 1.25 dc: round 0 tries 0.875, 1.10, 1.39, 1.75 dc -> 1.39 dc holds above 1.10 failing.
  const st::BallisticLimitSearch s = st::run_search(set, 1.25 * dc, v, 0.0, weird);
  const auto inv = s.inversions();
  REQUIRE(!inv.empty());
  CHECK(inv.front().perforated_diameter_m < inv.front().not_perforated_diameter_m);
  CHECK(inv.front().not_perforated_diameter_m ==
        Approx(1.25 * 0.7 * std::pow(2.0, 2.0 / 3.0) * dc).epsilon(1e-5));
  REQUIRE(s.status() == st::SearchStatus::converged);
  CHECK(*s.bracket().lower_m < dc);
  CHECK(*s.bracket().upper_m >= dc);
  // The monotonic function gives no inversion.
  CHECK(st::run_search(set, 1.25 * dc, v, 0.0, monotonic).inversions().empty());
}

TEST_CASE("search stops on max_runs, diameter limits and failed runs", "[unit][search]") {
  const double v = 5000.0;
  const double dc = threshold(v);
  st::SearchSettings set;
  set.max_runs = 3;
  const st::BallisticLimitSearch capped = st::run_search(set, dc, v, 0.0, monotonic);
  CHECK(capped.status() == st::SearchStatus::max_runs);
  CHECK(capped.runs().size() == 3);

  st::SearchSettings limited;
  limited.max_diameter_m = 2.0 * dc / 10.0;
  const st::BallisticLimitSearch unbracketed =
      st::run_search(limited, dc / 10.0, v, 0.0, monotonic);
  CHECK(unbracketed.status() == st::SearchStatus::unbracketed);
  CHECK_FALSE(unbracketed.bracket().closed());

  const st::BallisticLimitSearch failing = st::run_search(
      st::SearchSettings{}, dc, v, 0.0, [](double, double, double) { return st::Verdict::failed; });
  CHECK(failing.status() == st::SearchStatus::failed_run);
  CHECK(failing.runs().size() == 1);

  st::BallisticLimitSearch s(st::SearchSettings{}, dc);
  CHECK_THROWS_AS(s.record(1.234e-3, st::Verdict::perforated), std::logic_error);
  CHECK_THROWS_AS(st::BallisticLimitSearch(st::SearchSettings{}, -1.0), std::invalid_argument);
}

TEST_CASE("search result does not depend on the order verdicts arrive in", "[unit][search]") {
  st::SearchSettings set;
  set.diameters_per_round = 3;
  set.relative_tolerance = 0.02;
  const double v = 3000.0;
  st::BallisticLimitSearch forward(set, threshold(v) * 1.2);
  st::BallisticLimitSearch backward(set, threshold(v) * 1.2);
  for (auto r = forward.next_round(); !r.empty(); r = forward.next_round()) {
    for (double d : r) forward.record(d, monotonic(d, v, 0));
  }
  for (auto r = backward.next_round(); !r.empty(); r = backward.next_round()) {
    std::reverse(r.begin(), r.end());
    for (double d : r) backward.record(d, monotonic(d, v, 0));
  }
  CHECK(forward.bracket().lower_m == backward.bracket().lower_m);
  CHECK(forward.bracket().upper_m == backward.bracket().upper_m);
  CHECK(forward.rounds() == backward.rounds());
}

TEST_CASE("diameters are rounded to 6 significant digits", "[unit][search]") {
  CHECK(st::round_diameter(3.1234567891e-3) == 3.12346e-3);
  CHECK(st::round_diameter(0.003125) == 0.003125);
}
