// Validation of the scenario definitions (STYLE.md 6): each check names the
// key as it is written in a scene file (angles in degrees, "_deg"), the
// allowed range and the value got.  The ship, ice and water parts validate
// themselves (ship_model.cpp, ice_plugin).
#include "levelice/engine/scenario.hpp"

#include "levelice/error.hpp"
#include "levelice/validation.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace levelice {
namespace {

constexpr double kPi = std::numbers::pi;

/// An angle in rad as a message shows it (validation.hpp).
double to_deg(double rad) { return rounded_degrees(rad); }

}  // namespace

void IceSheetSpec::validate(const std::string& where) const {
  require_value(node_spacing > 0 && node_spacing <= 10.0, node_spacing, where,
                "ice_sheet.node_spacing", "> 0 and <= 10 m", "m");
  require_value(half_width > 0, half_width, where, "ice_sheet.half_width", "> 0 m", "m");
  // the edge is discretized at node_spacing over 2 half_width: bound the memory
  const double nodes = 2.0 * half_width / node_spacing;
  require(nodes <= 1e7, where, "ice_sheet.node_spacing",
          "gives " + format_number(std::ceil(nodes)) + " ice nodes over 2 x half_width = " +
              format_number(2.0 * half_width) + " m; at most 1e7 allowed (raise node_spacing or lower "
              "ice_sheet.half_width)");
  require_value(std::isfinite(edge_offset_range) && edge_offset_range >= 0 && edge_offset_range <= 1000,
                edge_offset_range, where, "ice_sheet.edge_offset_range", ">= 0 and <= 1000 m", "m");
  require_value(edge_distance >= 0, edge_distance, where, "ice_sheet.edge_distance",
                ">= 0 m (the stem must start outside the ice)", "m");
  require_value(std::abs(edge_angle) < kPi / 2, to_deg(edge_angle), where, "ice_sheet.edge_angle_deg",
                "in (-90, 90) deg", "deg");
  require_value(forget_distance == 0 || forget_distance >= 100, forget_distance, where,
                "ice_sheet.forget_distance", "0 (never) or >= 100 m", "m");
  require_value(forget_tolerance > 0 && forget_tolerance <= 10, forget_tolerance, where,
                "ice_sheet.forget_tolerance", "> 0 and <= 10 m", "m");
}

void InitialState::validate(const std::string& where) const {
  require_finite(x, where, "initial.x", "m");
  require_finite(y, where, "initial.y", "m");
  require_finite(to_deg(heading), where, "initial.heading_deg", "deg");
  require_finite(u, where, "initial.u", "m/s");
  require_finite(v, where, "initial.v", "m/s");
  require_finite(to_deg(r), where, "initial.yaw_rate_degps", "deg/s");
}

void ControlSpec::validate(const std::string& where, double max_rudder) const {
  require_value(propulsion >= 0 && propulsion <= 1, propulsion, where, "controls.propulsion",
                "in [0, 1] (fraction of full power)");
  // both sides converted from degrees the same way: compare with a hair of slack
  const double limit = max_rudder * (1.0 + 1e-12);
  const std::string range = "within +-" + format_number(to_deg(max_rudder)) +
                            " deg (the ship's rudder.max_angle_deg)";
  require_value(std::abs(rudder) <= limit, to_deg(rudder), where, "controls.rudder_deg", range, "deg");
  require_finite(rudder_step_time, where, "controls.rudder_step_time", "s");
  require_value(std::abs(rudder_step_angle) <= limit, to_deg(rudder_step_angle), where,
                "controls.rudder_step_deg", range, "deg");
  require_finite(to_deg(autopilot_heading), where, "controls.autopilot_heading_deg", "deg");
  require_value(autopilot_kp >= 0, autopilot_kp, where, "controls.autopilot_kp",
                ">= 0 (rad of rudder per rad of heading error)");
  require_value(autopilot_kd >= 0, autopilot_kd, where, "controls.autopilot_kd",
                ">= 0 (rad of rudder per rad/s of yaw rate)");
  require_value(zigzag_heading >= 0 && zigzag_heading < std::numbers::pi / 2, to_deg(zigzag_heading), where,
                "controls.zigzag_heading_deg", "in [0, 90) deg (0: no zig-zag)", "deg");
  if (zigzag_heading > 0)
    require(rudder_step_time >= 0 && rudder_step_angle != 0, where, "controls.zigzag_heading_deg",
            "a zig-zag starts at controls.rudder_step_time (>= 0) with the rudder at "
            "controls.rudder_step_deg (not 0)");
}

void MotionSpec::validate(const std::string& where) const {
  require(mode == Mode::free || mode == Mode::towed, where, "motion.mode",
          "must be \"free\" or \"towed\"");
  if (mode == Mode::towed) {
    require_value(towed_speed > 0, towed_speed, where, "motion.towed_speed",
                  "> 0 m/s when motion.mode = \"towed\"", "m/s");
  } else {
    require_value(towed_speed >= 0, towed_speed, where, "motion.towed_speed", ">= 0 m/s", "m/s");
  }
}

void HydrodynamicsSpec::validate(const std::string& where, const ShipModel& ship) const {
  require(model == Model::paper || model == Model::mmg, where, "hydrodynamics.model",
          "must be \"paper\" or \"mmg\"");
  require(model != Model::mmg || ship.mmg.has_value(), where, "hydrodynamics.model",
          "\"mmg\" needs the MMG coefficients, and the ship (" + ship.name +
              ") has no [mmg] section in its file (MODEL.md section 14)");
}

void StepperOptions::validate(const std::string& where) const {
  // below 1e-6 s Bullet's stepSimulation, which takes its step as a float,
  // drops the step (under FLT_EPSILON = 1.2e-7 s it is zero): the ship
  // would stand still and the run would say complete
  require_value(dt >= kMinTimeStep && dt <= 0.1, dt, where, "stepper.dt",
                "in [" + format_number(kMinTimeStep) + ", 0.1] s (a shorter step is lost in Bullet's float time)", "s");
  require_value(tolerance > 0 && tolerance < 1, tolerance, where, "stepper.tolerance",
                "> 0 and < 1 (relative change of the forces, Eq. 35)");
  require_value(break_tolerance >= 0 && break_tolerance < 1, break_tolerance, where, "stepper.break_tolerance",
                "in [0, 1) (the excess FV/Pf - 1 allowed at a located break)");
  require(max_iterations >= 1, where, "stepper.max_iterations",
          "must be >= 1 (got " + std::to_string(max_iterations) + ")");
}

void RunOptions::validate(const std::string& where) const {
  require_value(duration > 0, duration, where, "run.duration", "> 0 s", "s");
  require_value(steady_from >= 0 && steady_from < duration, steady_from, where, "run.steady_from",
                "in [0, run.duration) = [0, " + format_number(duration) + ") s", "s");
  require(record_every >= 1, where, "run.record_every",
          "must be >= 1 (got " + std::to_string(record_every) + ")");
  require(seed >= 0, where, "run.seed",
          "must be an integer >= 0 (got " + std::to_string(seed) + ")");
}

void ReferenceValues::validate(const std::string& where) const {
  require_value(paper_surge_ice_force >= 0 && paper_surge_ice_force < 1e12, paper_surge_ice_force, where,
                "reference.paper_surge_ice_force", "in [0, 1e12) N (0: none)", "N");
  require_value(trials_surge_ice_force >= 0 && trials_surge_ice_force < 1e12, trials_surge_ice_force, where,
                "reference.trials_surge_ice_force", "in [0, 1e12) N (0: none)", "N");
}

void Scenario::validate() const {
  const std::string where = source.empty() ? std::string("scenario") : source;
  // the name becomes file names (DIR/<name>.mp4, <name>-00000.png): one plain file name
  // (characters, not bytes: a UTF-8 character's continuation bytes are not counted)
  std::size_t characters = 0;
  for (char ch : name) characters += (static_cast<unsigned char>(ch) & 0xC0) != 0x80;
  bool plain = !name.empty() && characters <= 100 && name.front() != '.' && name.front() != '-';
  for (char ch : name) plain = plain && ch != '/' && ch != '\\' && static_cast<unsigned char>(ch) >= 0x20 && ch != 0x7f;
  require(plain, where, "name",
          "must be a plain file name: 1 to 100 characters, no '/', '\\' or control characters, not starting "
          "with '.' or '-' (got \"" + name + "\")");
  ship.validate(where);
  ice.validate(where);
  water.validate(where);
  sheet.validate(where);
  // hostile round 2 item 1: the displacing (submersion and friction) force of
  // Eq. 14-15 is Lindqvist's for a ship breaking its full breadth; a sheet
  // narrower than the ship is not level ice around it
  if (!sheet.open_water)
    require_value(sheet.half_width >= 0.5 * ship.dims.beam, sheet.half_width, where, "ice_sheet.half_width",
                  ">= half the ship's beam (dims.beam / 2 = " + format_number(0.5 * ship.dims.beam) +
                      " m): the sheet must reach past both sides of the ship (the displacing force of Eq. 14-15 "
                      "is for the ship's full breadth in ice)",
                  "m");
  initial.validate(where);
  controls.validate(where, ship.rudder.max_angle);
  motion.validate(where);
  hydrodynamics.validate(where, ship);
  stepper.validate(where);
  run.validate(where);
  reference.validate(where);
  // the step count, checked before it is computed as an integer
  const double steps = run.duration / stepper.dt;
  require_value(steps >= 1 && steps <= kMaxSteps, steps, where, "run.duration",
                "at least one and at most " + format_number(kMaxSteps) + " steps of stepper.dt = " +
                    format_number(stepper.dt) + " s (run.duration = " + format_number(run.duration) + " s)",
                "steps");
}

}  // namespace levelice
