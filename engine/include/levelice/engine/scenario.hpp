// A scenario: everything a run needs, as plain validated definitions
// (Box2D-style defs with defaults, validated when made; STYLE.md 6).
// scenes/ loads it from TOML; API users fill it in code.
#pragma once

#include "levelice/engine/ship_model.hpp"
#include "levelice/ice/properties.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace levelice {

/// The shortest stepper.dt, s: Bullet's stepSimulation takes the step as a
/// float and drops one below FLT_EPSILON (1.2e-7 s); this keeps a margin.
inline constexpr double kMinTimeStep = 1e-6;
/// The most steps a run may have (run.duration / stepper.dt): some 14 hours
/// of wall time at 50 us a step, and far from the integer step counter's limit.
inline constexpr double kMaxSteps = 1e9;

/// The initial intact ice: a straight edge across the ship's track, inclined
/// so that the first contact is not laterally symmetric (MODEL.md §3).
/// Keys: "ice_sheet.<name>".
struct IceSheetSpec {
  double node_spacing = 0.1;     ///< Delta, m (discretization length, Fig. 18)
  double edge_distance = 2.0;    ///< from the stem to the edge on the ship's track at t = 0, m
  double edge_angle = 0.17453292519943295;  ///< inclination of the edge to the normal of the track, rad (10 deg)
  double half_width = 1000.0;    ///< the edge extends this far either side of the track, m
  /// Ice farther than this from the ship is kept with less detail
  /// (IceEdge::forget_far: simplified to within forget_tolerance, every 10 s
  /// of simulated time), so that memory does not grow with the length of
  /// the channel, m; 0: never.  Nothing nearer changes, so no result does
  /// unless the ship comes back to ice it left that far behind.
  double forget_distance = 2000.0;
  double forget_tolerance = 0.5;   ///< m
  /// The initial edge lies a further U(0, edge_offset_range) ahead of the
  /// stem, drawn from run.seed: a perturbation that makes the realisations
  /// of an ensemble differ in uniform ice too (MODEL.md section 13), m; 0: none.
  double edge_offset_range = 0.0;
  /// No ice at all: the ship in open water (the manoeuvring tests of
  /// MODEL.md section 14); the [ice] and other [ice_sheet] values are unused.
  bool open_water = false;
  void validate(const std::string& where) const;
};

/// Initial ship state.  Keys: "initial.<name>".
struct InitialState {
  double x = 0, y = 0, heading = 0;   ///< m, m, rad
  double u = 0, v = 0, r = 0;         ///< m/s, m/s, rad/s
  void validate(const std::string& where) const;
};

/// Control inputs.  Keys: "controls.<name>".
struct ControlSpec {
  double propulsion = 1.0;      ///< power fraction k in [0, 1]
  double rudder = 0.0;          ///< rudder angle before the step, rad (+ to port)
  double rudder_step_time = -1; ///< time of the rudder step, s (< 0: none)
  double rudder_step_angle = 0; ///< rudder angle after the step, rad
  /// Heading autopilot (MODEL.md §10.4): rudder = clamp(-kp (psi - psi_ref) - kd r)
  /// while active (before the rudder step, if any).
  bool autopilot = false;
  double autopilot_heading = 0; ///< psi_ref, rad
  double autopilot_kp = 4.0;    ///< rad of rudder per rad of heading error
  double autopilot_kd = 40.0;   ///< rad of rudder per rad/s of yaw rate
  /// Zig-zag test (IMO; MODEL.md section 14) when > 0: from rudder_step_time
  /// the rudder is at +-|rudder_step_angle|, first with rudder_step_angle's
  /// sign, and is reversed each time the heading has deviated by this much
  /// from the heading at rudder_step_time in the direction of the turn, rad.
  double zigzag_heading = 0;
  void validate(const std::string& where, double max_rudder) const;
};

/// How the ship moves.  Keys: "motion.<name>".
struct MotionSpec {
  enum class Mode { free, towed };
  Mode mode = Mode::free;
  /// towed: the ship moves at this constant surge speed along its initial
  /// heading, with v = r = 0 (a model-basin towing test), m/s
  double towed_speed = 5.0;
  void validate(const std::string& where) const;
};

/// The Newmark stepper (MODEL.md §8).  Keys: "stepper.<name>".
struct StepperOptions {
  double dt = 0.01;              ///< delta t, s (MODEL.md section 8; 10 ms: VALIDATION.md section T)
  double tolerance = 1e-3;       ///< epsilon of Eq. 35
  int max_iterations = 30;       ///< per step
  bool coriolis = true;          ///< add the Coriolis-centripetal terms (MODEL.md §8 Decision)
  bool locate_breaks = true;     ///< place bending failures inside the step (MODEL.md §8)
  /// a located failure is committed once its zone's FV/Pf - 1 is at most
  /// this (and >= 0): the overshoot of the failure load allowed, a fraction
  /// of Pf; 0 locates to 1e-3 dt in time only (MODEL.md §12 decision 14)
  double break_tolerance = 0.003;
  void validate(const std::string& where) const;
};

/// The water forces on the hull, propeller and rudders (MODEL.md sections
/// 6-7 and 14).  Keys: "hydrodynamics.<name>".
struct HydrodynamicsSpec {
  enum class Model {
    paper,  ///< Eq. 16-23: Eq. 16's thrust, the rudder of MODEL.md section 6, cross-flow drag
    mmg     ///< the MMG standard method (mmg.hpp), from the ship file's [mmg]
  };
  Model model = Model::paper;
  void validate(const std::string& where, const ShipModel& ship) const;
};

/// Run length and outputs.  Keys: "run.<name>".
struct RunOptions {
  double duration = 300.0;       ///< simulated time, s
  double steady_from = 100.0;    ///< start of the steady window for means, s
  int record_every = 1;          ///< record every N-th step
  /// Chooses the realisation of everything random in the scenario (varying
  /// ice, wedge radius factors, the initial edge offset; MODEL.md section
  /// 13).  The same seed gives the same output, byte for byte.
  std::int64_t seed = 0;
  void validate(const std::string& where) const;
};

/// Published values the scene is compared with, for plots and reports only
/// (nothing in the simulation reads them).  Keys: "reference.<name>"; 0 = none.
struct ReferenceValues {
  double paper_surge_ice_force = 0;    ///< N, mean surge ice force of the paper's simulation
  double trials_surge_ice_force = 0;   ///< N, mean surge ice force measured in the full-scale trials
  void validate(const std::string& where) const;
};

struct Scenario {
  std::string name = "scenario";
  std::string source;            ///< file it was loaded from, if any
  ShipModel ship;
  IceProperties ice;
  WaterProperties water;
  IceSheetSpec sheet;
  InitialState initial;
  ControlSpec controls;
  MotionSpec motion;
  HydrodynamicsSpec hydrodynamics;
  StepperOptions stepper;
  RunOptions run;
  ReferenceValues reference;
  /// Validates every part; throws the first InputError, naming `source`.
  void validate() const;
};

}  // namespace levelice
