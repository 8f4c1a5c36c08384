// Pinned results (issue 15 item 6): the summaries of the three shipped
// scenes -- transit, turning (the paper's deterministic method, uniform ice)
// and towed -- against stored references, so that a change in the physics
// (or in the order of its arithmetic, which a chaotic run amplifies) cannot
// pass the suite unnoticed.
//
//   - Every number of summary.json is compared except the wall time and the
//     real-time factor: relative tolerance kRelTol (a run is deterministic,
//     so an unchanged build gives the same bits; the tolerance only absorbs
//     the last digit of a compiler's constant folding).
//   - Re-bless on purpose, after checking that the change is intended:
//       bash tools/bless-results.sh
//     (LEVELICE_BLESS=1 build/bin/test_scenes "[reference]"), then read
//     `git diff tests/scenes/references/results.json`: it lists every value
//     that moved, and the commit says why.
#include "levelice/engine/run.hpp"
#include "levelice/engine/simulation.hpp"
#include "levelice/scenes/loader.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using namespace levelice;

namespace {

constexpr double kRelTol = 1e-9;
const fs::path kReference = fs::path(LEVELICE_SOURCE_DIR) / "tests/scenes/references/results.json";

json summary_of(const std::string& scene) {
  const Scenario sc = load_scenario(std::string(LEVELICE_SCENES_DIR) + "/" + scene + ".toml");
  RunSettings settings;
  settings.bullet_world = true;   // as `levelice run` does
  const RunResult r = run(sc, settings);
  REQUIRE(r.complete());
  json j = summary_json(sc, r);
  j.erase("wall_time_s");
  j.erase("real_time_factor");
  j.erase("source");   // an absolute path
  return j;
}

/// Every number in `actual` against `expected`, recursively; `path` names it.
void compare(const json& expected, const json& actual, const std::string& path) {
  if (expected.is_object()) {
    REQUIRE(actual.is_object());
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      INFO(path + "." + it.key() + " is in the reference but not in the run");
      REQUIRE(actual.contains(it.key()));
      compare(it.value(), actual[it.key()], path + "." + it.key());
    }
    for (auto it = actual.begin(); it != actual.end(); ++it) {
      INFO(path + "." + it.key() + " is new: re-bless (tools/bless-results.sh)");
      CHECK(expected.contains(it.key()));
    }
  } else if (expected.is_array()) {
    REQUIRE(actual.is_array());
    REQUIRE(actual.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) compare(expected[i], actual[i], path + "[" + std::to_string(i) + "]");
  } else if (expected.is_number() && actual.is_number()) {
    const double e = expected.get<double>(), a = actual.get<double>();
    INFO(path << ": reference " << e << ", now " << a << " (relative tolerance " << kRelTol << ")");
    CHECK(std::abs(a - e) <= kRelTol * std::max(1.0, std::abs(e)));
  } else {
    INFO(path << ": reference " << expected.dump() << ", now " << actual.dump());
    CHECK(expected == actual);
  }
}

}  // namespace

TEST_CASE("pinned results: transit, turning and towed give their stored summaries", "[reference]") {
  json now;
  for (const char* scene : {"transit", "turning", "towed"}) now[scene] = summary_of(scene);
  if (std::getenv("LEVELICE_BLESS")) {
    fs::create_directories(kReference.parent_path());
    std::ofstream(kReference) << now.dump(2) << "\n";
    WARN("blessed " << kReference.string());
    return;
  }
  if (!fs::exists(kReference)) FAIL("no reference " << kReference.string() << ": bless it with tools/bless-results.sh");
  std::ifstream in(kReference);
  const json ref = json::parse(in);
  for (const char* scene : {"transit", "turning", "towed"}) {
    INFO("scene " << scene);
    REQUIRE(ref.contains(scene));
    compare(ref[scene], now[scene], scene);
  }
}

TEST_CASE("a ship stopped by ice it cannot break converges at every step", "[thick]") {
  // The transit's ship at full power into 3 m ice (MODEL.md section 12,
  // decisions 24-25): it stops at the edge and stands with its stem and
  // sides pressed into the ice, sliding speeds near zero.  Before the
  // friction's smoothing and the relaxed iteration 95 of its 24 000 steps
  // did not converge (29 with the relaxation but Eq. 6-7's full friction at
  // any speed, ice.friction_smoothing_speed = 0).
  Scenario sc = load_scenario(std::string(LEVELICE_SCENES_DIR) + "/transit.toml");
  apply_overrides(sc, {"ice.thickness=3", "run.duration=120", "run.steady_from=60"});
  ShipSimulation sim(sc);
  while (sim.time() < 120.0 - 1e-9) sim.step();
  CHECK(std::abs(sim.state().nu(0)) < 0.1);   // it stands
  CHECK(sim.counters().nonconverged_steps == 0);
  CHECK(sim.counters().breaks > 0);           // it broke what it could at first
}
