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

/// The one-line report printed by `levelice run`.
std::string run_report(const RunOutcome& r);

}  // namespace levelice::cli
