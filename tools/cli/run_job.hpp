// One run of a scenario, as the `run` subcommand and every sweep, the
// calibration and the renderer do it: step the standalone world, record the
// time series (optional), accumulate the steady-window statistics, and build
// summary.json.  Numerical trouble and a stop request end the run cleanly:
// what was computed is kept and the summary says why it is incomplete.
#pragma once

#include "output.hpp"

#include "levelice/engine/recorder.hpp"
#include "levelice/engine/scenario.hpp"
#include "levelice/engine/simulation.hpp"
#include "levelice/ice/lindqvist.hpp"

#include <functional>
#include <string>

namespace levelice::cli {

struct RunRequest {
  /// Output folder for timeseries.csv and summary.json; empty: write nothing.
  fs::path dir;
  bool write_timeseries = true;
  /// A progress line on stderr (only where stderr is a terminal).
  bool progress = false;
  /// Step the ship through a Bullet world (StandaloneWorld, as an API user
  /// would) or call ShipSimulation::step() directly.  Same results (the
  /// Bullet action only calls step()); runs on several threads use false,
  /// because Bullet's stepSimulation profiler keeps global state.
  bool bullet_world = true;
  /// Called after every step (e.g. to take video frames); must not change the simulation.
  std::function<void(const ShipSimulation&)> on_step;
  /// Called after every step (after on_step); returning true ends the run
  /// there, as complete (e.g. a sweep detected a steady state).
  std::function<bool(const ShipSimulation&)> until;
};

struct RunOutcome {
  json summary;
  SteadyStatistics steady;
  RunCounters counters;
  double final_speed = 0;
  LindqvistResult lindqvist;  ///< at the mean steady speed
  int exit_code = kOk;       ///< kOk, kNumerical or kInterrupted
  std::string stopped;       ///< why the run ended early, if it did
};

/// Runs `sc` to its duration.  Throws InputError on an invalid scenario and
/// IoError when an output cannot be written.
RunOutcome run_scenario(const Scenario& sc, const RunRequest& req);

/// A run with more than this fraction of non-converged steps is flagged
/// (summary.json "nonconverged_flag", a warning on stderr).
inline constexpr double kNonconvergedLimit = 0.01;

/// A free ship whose |u| stays below this over the last 10 s has stalled in
/// the ice (summary.json "stalled"), m/s.
inline constexpr double kStalledSpeed = 0.1;

/// The warning for a flagged run, or "" when it is not flagged.
std::string nonconverged_warning(const RunOutcome& r);

/// The one-line report printed by `levelice run`.
std::string run_report(const RunOutcome& r);

}  // namespace levelice::cli
