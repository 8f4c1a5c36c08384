// Locating a failure inside a step (engine/break_location.hpp): Illinois
// regula falsi on functions with known roots.
#include "levelice/engine/break_location.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace levelice;

TEST_CASE("a linear g: the secant hits the root at the first trial", "[break_location]") {
  FailureBracket b{0, 1, -0.37, 0.63};   // g(f) = f - 0.37
  int trials = 0, uppers = 0;
  const double f = locate_failure(b, 1e-6, 8, [&](double x) { ++trials; return x - 0.37; }, [&] { ++uppers; });
  CHECK(f == Approx(0.37).margin(1e-15));
  CHECK(uppers == 1);            // g(0.37) = 0 >= 0: the trial is the new upper end
  CHECK(trials >= 1);
}

TEST_CASE("a curved g: the bracket keeps g(lo) < 0 <= g(hi) and closes on the root from both sides",
          "[break_location]") {
  // g(f) = f^3 + f - 0.5 on (0, 1]: one root, 0.4238537991...; plain regula falsi would keep hi = 1
  auto g = [](double x) { return x * x * x + x - 0.5; };
  const double root = 0.42385379912;
  FailureBracket b{0, 1, g(0), g(1)};
  std::vector<double> his;
  const double f = locate_failure(b, 1e-10, 50, [&](double x) { return g(x); }, [&] { his.push_back(b.hi); });
  CHECK(f == Approx(root).margin(1e-9));
  CHECK(b.hi - b.lo <= 1e-10);
  CHECK(g(b.lo) < 0);
  CHECK(g(b.hi) >= 0);
  CHECK(b.hi >= root);           // never committed before the failure
  REQUIRE(his.size() >= 2);      // the upper end moved (Illinois), it did not stick at 1
  for (std::size_t i = 1; i < his.size(); ++i) CHECK(his[i] < his[i - 1]);
}

TEST_CASE("the step's budget: at most max_iterations trials, and none once the bracket is within tolerance",
          "[break_location]") {
  auto g = [](double x) { return std::exp(5 * x) - 2; };   // root ln 2 / 5 = 0.138629...
  FailureBracket b{0, 1, g(0), g(1)};
  int trials = 0;
  const double f = locate_failure(b, 1e-12, 8, [&](double x) { ++trials; return g(x); }, [] {});
  CHECK(trials == 8);
  CHECK(f >= std::log(2.0) / 5);
  CHECK(f - std::log(2.0) / 5 < 0.05);   // 8 trials of a step: within a few per cent of it
  FailureBracket tight{0.1, 0.1 + 1e-4, -1, 1};
  trials = 0;
  CHECK(locate_failure(tight, 1e-3, 8, [&](double) { ++trials; return 0.0; }, [] {}) == 0.1 + 1e-4);
  CHECK(trials == 0);
}

TEST_CASE("an excess tolerance stops once g at the upper end is within it, aiming inside it",
          "[break_location]") {
  // linear g = f - 0.37: the secant aimed at g = tol/2 lands there, inside (0, tol]: one trial
  {
    FailureBracket b{0, 1, -0.37, 0.63};
    int trials = 0;
    const double f = locate_failure(b, 1e-6, 8, [&](double x) { ++trials; return x - 0.37; }, [] {}, 0.01);
    CHECK(trials == 1);
    CHECK(f == Approx(0.375).margin(1e-12));
    CHECK(b.g_hi == Approx(0.005).margin(1e-12));
  }
  // the same g without it closes the bracket to 1e-6: more trials, the root itself
  {
    FailureBracket b{0, 1, -0.37, 0.63};
    int trials = 0;
    locate_failure(b, 1e-6, 8, [&](double x) { ++trials; return x - 0.37; }, [] {});
    CHECK(trials > 1);
  }
  // curved g: every accepted upper end has g >= 0, and the search stops at the first with g <= tol
  auto g = [](double x) { return std::exp(5 * x) - 2; };   // root ln 2 / 5
  for (double tol : {0.1, 0.01, 0.001}) {
    INFO("tolerance " << tol);
    FailureBracket b{0, 1, g(0), g(1)};
    std::vector<double> excess;
    int trials = 0;
    const double f = locate_failure(b, 1e-12, 50, [&](double x) { ++trials; return g(x); },
                                    [&] { excess.push_back(g(b.hi)); }, tol);
    REQUIRE(!excess.empty());
    CHECK(g(f) >= 0);
    CHECK(g(f) <= tol);
    for (std::size_t i = 0; i + 1 < excess.size(); ++i) CHECK(excess[i] > tol);   // it went on only while above
    CHECK(g(b.lo) < 0);
    CHECK(trials <= 12);
  }
}
