// Ship and scene files (TOML) and their validation: the only layer that
// knows file formats (DESIGN.md).  Bad input fails at load time with an
// InputError naming the file, the dotted key and what is allowed
// (STYLE.md 6); nothing is silently defaulted except keys that are left out.
//
// Units in files: a key without a unit suffix is in SI (m, s, kg, N, Pa,
// m/s, -); a suffix names the unit the loader converts from:
//   _deg    degrees            -> rad
//   _degps  degrees per second -> rad/s
//   _kn     knots              -> m/s (x 1852/3600)
//   _t      tonnes-force       -> N (x 1000 x 9.81, MODEL.md section 2)
//   _kW     kilowatts          -> W
//
// A ship file (scenes/ships/tor_viking_ii.toml) has
//   name
//   [dims]         lpp, lwl, beam, draught, stem_angle_deg, entrance_angle_deg
//   [mass]         mass, inertia_zz, a11, a22, a66, a26
//   [propulsion]   bollard_pull_t, open_water_speed_kn, diameter, count,
//                  power_kW, wake_fraction
//   [rudder]       count, area, aspect_ratio, x, max_angle_deg, drag_cd0,
//                  slipstream_factor, flow_straightening
//   [water_forces] crossflow_cd, draught, x_aft, x_fwd, wetted_surface
//                  (the waterline length is dims.lwl, the one LWL)
//   [hull]         waterline = [[x, y, slope_deg], ...] (required: closed,
//                  counter-clockwise, slope in (0, 90] deg; Hull::make)
// A scene file (scenes/transit.toml) has
//   name, ship (path of the ship file, relative to the scene file; required)
//   [ice]          density, youngs_modulus, poisson_ratio, crushing_strength,
//                  flexural_strength, friction, thickness, bending_cf,
//                  radius_cl, radius_cv, min_opening_angle_deg,
//                  min_radius_fraction, min_ramp_depth,
//                  friction_smoothing_speed
//   [water]        density, kinematic_viscosity, gravity
//   [ice_sheet]    node_spacing, edge_distance, edge_angle_deg, half_width,
//                  forget_distance, forget_tolerance
//   [initial]      x, y, heading_deg, u, v, yaw_rate_degps
//   [controls]     propulsion, rudder_deg, rudder_step_time, rudder_step_deg,
//                  autopilot, autopilot_heading_deg, autopilot_kp,
//                  autopilot_kd
//   [motion]       mode ("free" | "towed"), towed_speed
//   [stepper]      dt, tolerance, max_iterations, coriolis, locate_breaks, break_tolerance
//   [run]          duration, steady_from, record_every
// Keys left out keep the defaults of the structs' initializers.
#pragma once

#include "levelice/engine/scenario.hpp"
#include "levelice/engine/ship_model.hpp"

#include <string>
#include <vector>

namespace levelice {

/// Loads a ship file and validates it (ShipModel::validate, Hull::make).
/// Throws InputError(path, key, ...) for an unreadable file, a TOML syntax
/// error (with line and column), an unknown key (with the nearest valid
/// key), a value of the wrong type (naming the expected type), a missing
/// [hull] waterline or a value out of range.
ShipModel load_ship(const std::string& path);

/// Loads a scene file, the ship file it names (relative to the scene file's
/// folder unless absolute) and validates the whole (Scenario::validate).
/// Scenario::source is `path`; Scenario::name defaults to the file's stem.
/// Throws InputError as load_ship, naming the file where the error is.
Scenario load_scenario(const std::string& path);

/// As load_ship and load_scenario, from a document in memory; `name`
/// stands for the file in messages, and a scene's relative ship path is
/// resolved against name's folder.  (Fuzzers and API users.)
ShipModel load_ship_text(const std::string& text, const std::string& name);
Scenario load_scenario_text(const std::string& text, const std::string& name);

/// Sets one value as the command line's `--set ice.thickness=0.8` does:
/// `dotted_key` is a scene key (see scenario_keys()), or "ship." followed by
/// a ship-file key (e.g. "ship.rudder.area"); `value` is TOML value syntax
/// ("0.8", "true", "[1, 2]", "\"towed\""; a text that is not a TOML value
/// is taken as a string, so `motion.mode=towed` works).  Same conversions
/// and checks as in a file, then the scenario is validated; on error
/// nothing changes and InputError("--set", key, ...) is thrown.
void apply_override(Scenario& scenario, const std::string& dotted_key, const std::string& value);

/// Applies "key=value" assignments in order, then validates once (so that
/// e.g. run.duration and run.steady_from can be changed together).
/// Throws InputError("--set", ...); on error nothing changes.
void apply_overrides(Scenario& scenario, const std::vector<std::string>& assignments);

/// Every valid dotted key of a scene file, "ship" included, followed by the
/// overridable ship keys ("ship.<ship file key>"), in file order.
std::vector<std::string> scenario_keys();

/// Every valid dotted key of a ship file, in file order.
std::vector<std::string> ship_keys();

/// The folder of the built-in scene and ship files: the environment variable
/// LEVELICE_SCENES_DIR when set; else the source tree's scenes/ when it is
/// still there (a build tree); else the installed share/levelice/scenes (an
/// installed library or command, issue 17 case 17).  CMake users of the
/// installed package also get it as levelice_SCENES_DIR.
std::string scenes_dir();

/// scenes_dir() + "/transit.toml": the built-in transit scene.
std::string default_scene_path();

}  // namespace levelice
