// The TOML loader of ship and scene files (format: loader.hpp).
//
// Design: each file kind has a schema, a list of Fields in file order.  A
// Field knows its dotted key and how to read a TOML node into the target
// struct, converting units (suffixes _deg, _degps, _kn, _t, _kW) to SI.
// Loading walks the parsed document: every leaf key must be in the schema
// (else: refused, with the nearest valid key by edit distance); every value
// must have the Field's type (else: refused, naming the expected type).
// After loading, the definitions validate themselves (ranges), so a file and
// a `--set` go through the same conversions and the same checks.
#include "levelice/scenes/loader.hpp"
#include "levelice/scenes/hull_import.hpp"

#include "levelice/error.hpp"
#include "levelice/validation.hpp"

#include <toml++/toml.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

namespace levelice {
namespace {

namespace fs = std::filesystem;

// ---- units: file unit -> SI ----------------------------------------------

double si(double v) { return v; }
/// deg -> rad as v / 180 * pi, so that 90 and 45 deg give pi/2 and pi/4 exactly.
double from_deg(double v) { return deg_to_rad(v); }
double from_knots(double v) { return v * 1852.0 / 3600.0; }
/// tonnes-force -> N with g = 9.81 m/s^2 (MODEL.md section 2: 202 t = 1 981 620 N)
double from_tonnes_force(double v) { return v * 1000.0 * 9.81; }
double from_kW(double v) { return v * 1000.0; }
using Convert = double (*)(double);

// ---- reading typed values ------------------------------------------------

/// What a reader gets to report an error: the file (or "--set"), the
/// dotted key as the user wrote it, and the folder that relative paths in
/// the file are relative to.
struct Context {
  std::string where;
  std::string key;
  fs::path base_dir;
};

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

/// " (line N)" when the node came from a file, else "".
std::string at_line(const toml::node& n) {
  const auto line = n.source().begin.line;
  // a --set value is parsed as one line of its own: no file line to name (hostile round 3)
  if (n.source().path && *n.source().path == "--set") return std::string();
  return line > 0 ? " (line " + std::to_string(line) + ")" : std::string();
}

std::string show(double v) { return format_number(v); }

[[noreturn]] void wrong_type(const toml::node& n, const Context& c, const std::string& expected) {
  throw InputError(c.where, c.key, "expected " + expected + ", got " + type_name(n) + at_line(n));
}

double read_number(const toml::node& n, const Context& c) {
  double v = 0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    wrong_type(n, c, "a number");
  }
  if (!std::isfinite(v))
    throw InputError(c.where, c.key, "must be a finite number (got " + show(v) + ")" + at_line(n));
  return v;
}

int read_int(const toml::node& n, const Context& c) {
  const auto* i = n.as_integer();
  if (!i) wrong_type(n, c, "an integer");
  const std::int64_t v = i->get();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw InputError(c.where, c.key,
                     "integer out of range: must be in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
                         std::to_string(std::numeric_limits<int>::max()) + "] (got " + std::to_string(v) + ")" +
                         at_line(n));
  return static_cast<int>(v);
}

bool read_bool(const toml::node& n, const Context& c) {
  const auto* b = n.as_boolean();
  if (!b) wrong_type(n, c, "a boolean (true or false)");
  return b->get();
}

std::string read_string(const toml::node& n, const Context& c) {
  const auto* s = n.as_string();
  if (!s) wrong_type(n, c, "a string");
  return s->get();
}

// ---- schemas -------------------------------------------------------------

template <class T>
struct Field {
  std::string key;  ///< dotted, as in the file
  std::function<void(T&, const toml::node&, const Context&)> read;
  /// The key the definitions' validate() names this value by: the struct
  /// member's, in SI ("propulsion.bollard_pull" for the file's
  /// "propulsion.bollard_pull_t"); the file key when it has no unit suffix.
  std::string si_key = key;
};

/// The SI key of a file key: the key without the unit suffix its conversion
/// implies (_deg or _degps for from_deg, _kn, _t, _kW); a schema entry
/// whose key lacks it is a programming error.
std::string si_key_of(const std::string& key, Convert convert) {
  std::vector<std::string> suffixes;
  if (convert == from_deg) suffixes = {"_degps", "_deg"};
  if (convert == from_knots) suffixes = {"_kn"};
  if (convert == from_tonnes_force) suffixes = {"_t"};
  if (convert == from_kW) suffixes = {"_kW"};
  if (suffixes.empty()) return key;
  for (const auto& suffix : suffixes)
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return key.substr(0, key.size() - suffix.size());
  throw std::logic_error("loader schema: key " + key + " lacks the unit suffix of its conversion");
}

template <class T, class P>
Field<T> number(std::string key, P T::*part, double P::*member, Convert convert = si) {
  std::string si_key = si_key_of(key, convert);
  return {std::move(key),
          [part, member, convert](T& t, const toml::node& n, const Context& c) {
            (t.*part).*member = convert(read_number(n, c));
          },
          std::move(si_key)};
}

template <class T, class P>
Field<T> integer(std::string key, P T::*part, int P::*member) {
  return {std::move(key), [part, member](T& t, const toml::node& n, const Context& c) {
            (t.*part).*member = read_int(n, c);
          }};
}

template <class T, class P>
Field<T> boolean(std::string key, P T::*part, bool P::*member) {
  return {std::move(key), [part, member](T& t, const toml::node& n, const Context& c) {
            (t.*part).*member = read_bool(n, c);
          }};
}

/// A value of the ship's optional [mmg] section: its first key makes the
/// section (MmgHullParams, every coefficient missing until given).
Field<ShipModel> mmg_number(std::string key, double MmgHullParams::*member, Convert convert = si) {
  std::string si_key = si_key_of(key, convert);
  return {std::move(key),
          [member, convert](ShipModel& t, const toml::node& n, const Context& c) {
            if (!t.mmg) t.mmg.emplace();
            (*t.mmg).*member = convert(read_number(n, c));
          },
          std::move(si_key)};
}

/// [hull] waterline = [[x, y, slope_deg], ...] -> Hull::make (which checks
/// closure, node count, orientation and self-intersection).
void read_waterline(ShipModel& ship, const toml::node& n, const Context& c) {
  const auto* rows = n.as_array();
  if (!rows) wrong_type(n, c, "an array of [x, y, slope_deg] nodes");
  std::vector<Vec2> points;
  std::vector<double> slopes;
  points.reserve(rows->size());
  slopes.reserve(rows->size());
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const toml::node& row = *rows->get(i);
    // 0-based, as Hull::make counts nodes and segments
    const std::string node = "node " + std::to_string(i) + at_line(row) + ": ";
    const auto* xyz = row.as_array();
    if (!xyz || xyz->size() != 3 ||
        !std::all_of(xyz->begin(), xyz->end(), [](const toml::node& e) { return e.is_number(); }))
      throw InputError(c.where, c.key,
                       node + "expected [x, y, slope_deg] (3 numbers: m, m, deg), got " +
                           (xyz ? "an array of " + std::to_string(xyz->size()) + " elements"
                                : type_name(row)));
    double v[3];
    for (std::size_t k = 0; k < 3; ++k) {
      v[k] = *xyz->get(k)->value<double>();
      if (!std::isfinite(v[k]))
        throw InputError(c.where, c.key, node + "must be finite numbers (got " + show(v[k]) + ")");
    }
    if (!(v[2] > 0.0 && v[2] <= 90.0))
      throw InputError(c.where, c.key,
                       node + "slope must be in (0, 90] deg (got " + show(v[2]) + " deg)");
    points.emplace_back(v[0], v[1]);
    slopes.push_back(from_deg(v[2]));
  }
  ship.hull = Hull::make(points, slopes, c.where, c.key);
}

fs::path resolve(const fs::path& base_dir, const std::string& file);

/// [hull] mesh, draught, spacing, up, scale: a hull surface the loader
/// slices (finish_hull_mesh).  Not on the command line: a --set would change
/// the source without slicing it again.
Field<ShipModel> hull_mesh_key(const std::string& key,
                               std::function<void(HullMeshSource&, const toml::node&, const Context&)> read) {
  return {key, [key, read](ShipModel& s, const toml::node& n, const Context& c) {
            require(c.where != "--set", c.where, c.key,
                    "the hull mesh's keys cannot be set on the command line: edit the ship file");
            if (!s.hull_mesh) s.hull_mesh.emplace();
            read(*s.hull_mesh, n, c);
          }};
}

const std::vector<Field<ShipModel>>& ship_schema() {
  using S = ShipModel;
  static const std::vector<Field<S>> fields = [] {
    std::vector<Field<S>> f;
    f.push_back({"name", [](S& s, const toml::node& n, const Context& c) { s.name = read_string(n, c); }});
    f.push_back(number("dims.lpp", &S::dims, &MainDimensions::lpp));
    f.push_back(number("dims.lwl", &S::dims, &MainDimensions::lwl));
    f.push_back(number("dims.beam", &S::dims, &MainDimensions::beam));
    f.push_back(number("dims.draught", &S::dims, &MainDimensions::draught));
    f.push_back(number("dims.stem_angle_deg", &S::dims, &MainDimensions::stem_angle, from_deg));
    f.push_back(number("dims.entrance_angle_deg", &S::dims, &MainDimensions::entrance_angle, from_deg));
    f.push_back(number("mass.mass", &S::mass, &MassProperties::mass));
    f.push_back(number("mass.inertia_zz", &S::mass, &MassProperties::inertia_zz));
    f.push_back(number("mass.a11", &S::mass, &MassProperties::a11));
    f.push_back(number("mass.a22", &S::mass, &MassProperties::a22));
    f.push_back(number("mass.a66", &S::mass, &MassProperties::a66));
    f.push_back(number("mass.a26", &S::mass, &MassProperties::a26));
    f.push_back(number("propulsion.bollard_pull_t", &S::propulsion, &PropulsionParams::bollard_pull,
                       from_tonnes_force));
    f.push_back(number("propulsion.open_water_speed_kn", &S::propulsion,
                       &PropulsionParams::open_water_speed, from_knots));
    f.push_back(number("propulsion.diameter", &S::propulsion, &PropulsionParams::diameter));
    f.push_back(integer("propulsion.count", &S::propulsion, &PropulsionParams::count));
    f.push_back(number("propulsion.power_kW", &S::propulsion, &PropulsionParams::power, from_kW));
    f.push_back(number("propulsion.wake_fraction", &S::propulsion, &PropulsionParams::wake_fraction));
    f.push_back(integer("rudder.count", &S::rudder, &RudderParams::count));
    f.push_back(number("rudder.area", &S::rudder, &RudderParams::area));
    f.push_back(number("rudder.aspect_ratio", &S::rudder, &RudderParams::aspect_ratio));
    f.push_back(number("rudder.x", &S::rudder, &RudderParams::x));
    f.push_back(number("rudder.max_angle_deg", &S::rudder, &RudderParams::max_angle, from_deg));
    f.push_back(number("rudder.max_rate_degps", &S::rudder, &RudderParams::max_rate, from_deg));
    f.push_back(number("rudder.drag_cd0", &S::rudder, &RudderParams::drag_cd0));
    f.push_back(number("rudder.slipstream_factor", &S::rudder, &RudderParams::slipstream_factor));
    f.push_back(number("rudder.flow_straightening", &S::rudder, &RudderParams::flow_straightening));
    f.push_back(number("water_forces.crossflow_cd", &S::water_forces, &WaterForceParams::crossflow_cd));
    f.push_back(number("water_forces.draught", &S::water_forces, &WaterForceParams::draught));
    f.push_back(number("water_forces.x_aft", &S::water_forces, &WaterForceParams::x_aft));
    f.push_back(number("water_forces.x_fwd", &S::water_forces, &WaterForceParams::x_fwd));
    f.push_back(number("water_forces.wetted_surface", &S::water_forces, &WaterForceParams::wetted_surface));
    f.push_back(mmg_number("mmg.x_midship", &MmgHullParams::x_midship));
    f.push_back(mmg_number("mmg.r0", &MmgHullParams::r0));
    f.push_back(mmg_number("mmg.x_vv", &MmgHullParams::x_vv));
    f.push_back(mmg_number("mmg.x_vr", &MmgHullParams::x_vr));
    f.push_back(mmg_number("mmg.x_rr", &MmgHullParams::x_rr));
    f.push_back(mmg_number("mmg.x_vvvv", &MmgHullParams::x_vvvv));
    f.push_back(mmg_number("mmg.y_v", &MmgHullParams::y_v));
    f.push_back(mmg_number("mmg.y_r", &MmgHullParams::y_r));
    f.push_back(mmg_number("mmg.y_vvv", &MmgHullParams::y_vvv));
    f.push_back(mmg_number("mmg.y_vvr", &MmgHullParams::y_vvr));
    f.push_back(mmg_number("mmg.y_vrr", &MmgHullParams::y_vrr));
    f.push_back(mmg_number("mmg.y_rrr", &MmgHullParams::y_rrr));
    f.push_back(mmg_number("mmg.n_v", &MmgHullParams::n_v));
    f.push_back(mmg_number("mmg.n_r", &MmgHullParams::n_r));
    f.push_back(mmg_number("mmg.n_vvv", &MmgHullParams::n_vvv));
    f.push_back(mmg_number("mmg.n_vvr", &MmgHullParams::n_vvr));
    f.push_back(mmg_number("mmg.n_vrr", &MmgHullParams::n_vrr));
    f.push_back(mmg_number("mmg.n_rrr", &MmgHullParams::n_rrr));
    f.push_back(mmg_number("mmg.t_r", &MmgHullParams::t_r));
    f.push_back(mmg_number("mmg.a_h", &MmgHullParams::a_h));
    f.push_back(mmg_number("mmg.x_h", &MmgHullParams::x_h));
    f.push_back(mmg_number("mmg.gamma_r_minus", &MmgHullParams::gamma_r_minus));
    f.push_back(mmg_number("mmg.gamma_r_plus", &MmgHullParams::gamma_r_plus));
    f.push_back(mmg_number("mmg.l_r", &MmgHullParams::l_r));
    f.push_back(mmg_number("mmg.epsilon", &MmgHullParams::epsilon));
    f.push_back(mmg_number("mmg.kappa", &MmgHullParams::kappa));
    f.push_back(mmg_number("mmg.eta", &MmgHullParams::eta));
    f.push_back(mmg_number("mmg.f_alpha", &MmgHullParams::f_alpha));
    f.push_back(mmg_number("mmg.stall_angle_deg", &MmgHullParams::stall_angle, from_deg));
    f.push_back(mmg_number("mmg.r_prime_max", &MmgHullParams::r_prime_max));
    f.push_back(mmg_number("mmg.t_p", &MmgHullParams::t_p));
    f.push_back(mmg_number("mmg.w_p0", &MmgHullParams::w_p0));
    f.push_back(mmg_number("mmg.k0", &MmgHullParams::k0));
    f.push_back(mmg_number("mmg.k1", &MmgHullParams::k1));
    f.push_back(mmg_number("mmg.k2", &MmgHullParams::k2));
    f.push_back(mmg_number("mmg.x_p", &MmgHullParams::x_p));
    f.push_back(mmg_number("mmg.c1", &MmgHullParams::c1));
    f.push_back(mmg_number("mmg.c2_plus", &MmgHullParams::c2_plus));
    f.push_back(mmg_number("mmg.c2_minus", &MmgHullParams::c2_minus));
    f.push_back(mmg_number("mmg.rps", &MmgHullParams::rps));
    f.push_back(number("ice_calibration.radius_cl", &S::ice_calibration, &IceCalibration::radius_cl));
    f.push_back(number("ice_calibration.radius_cv", &S::ice_calibration, &IceCalibration::radius_cv));
    f.push_back({"hull.waterline", read_waterline});
    f.push_back(hull_mesh_key("hull.mesh", [](HullMeshSource& h, const toml::node& n, const Context& c) {
      h.path = resolve(c.base_dir, read_string(n, c)).string();
    }));
    f.push_back(hull_mesh_key("hull.draught", [](HullMeshSource& h, const toml::node& n, const Context& c) {
      h.draught = read_number(n, c);
    }));
    f.push_back(hull_mesh_key("hull.spacing", [](HullMeshSource& h, const toml::node& n, const Context& c) {
      h.spacing = read_number(n, c);
    }));
    f.push_back(hull_mesh_key("hull.up", [](HullMeshSource& h, const toml::node& n, const Context& c) {
      h.up = read_string(n, c);
    }));
    f.push_back(hull_mesh_key("hull.scale", [](HullMeshSource& h, const toml::node& n, const Context& c) {
      h.scale = read_number(n, c);
    }));
    return f;
  }();
  return fields;
}

fs::path resolve(const fs::path& base_dir, const std::string& file) {
  const fs::path p(file);
  return (p.is_absolute() || base_dir.empty() ? p : base_dir / p).lexically_normal();
}

/// Why `path` cannot be read as a file, in words ("" when it can): the
/// system's reason, not always "no such file" (hostile round 2 item 11: a
/// symlink loop or a too-long name used to be reported as missing).
std::string unreadable_reason(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) return "no such file";
    if (err == ENOTDIR) return "a part of the path is not a folder";
    if (err == ELOOP) return "too many levels of symbolic links (a symbolic link loop?)";
    if (err == ENAMETOOLONG) return "file name too long";
    std::string r = std::strerror(err);
    if (!r.empty()) r[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(r[0])));
    return r;
  }
  if (!S_ISREG(st.st_mode)) return "not a regular file";
  if (::access(path.c_str(), R_OK) != 0) return errno == EACCES ? "permission denied" : std::strerror(errno);
  return "";
}

/// Reads a whole file; refuses a missing, unreadable or non-regular file.
std::string read_file(const std::string& path, const std::string& where, const std::string& key) {
  if (const std::string why = unreadable_reason(path); !why.empty())
    throw InputError(where, key, "cannot open '" + path + "': " + why);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, key, "cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(where, key, "cannot read '" + path + "': a read error");
  return text.str();
}

ShipModel load_ship_file(const fs::path& path);

/// ship = "ships/x.toml": the ship file, relative to the scene's folder.
void read_ship_reference(Scenario& s, const toml::node& n, const Context& c) {
  const fs::path ship_path = resolve(c.base_dir, read_string(n, c));
  if (const std::string why = unreadable_reason(ship_path.string()); !why.empty())
    throw InputError(c.where, c.key, "cannot open ship file '" + ship_path.string() + "': " + why + at_line(n));
  s.ship = load_ship_file(ship_path);
}

void read_hydrodynamics_model(Scenario& s, const toml::node& n, const Context& c) {
  const std::string model = read_string(n, c);
  if (model == "paper") {
    s.hydrodynamics.model = HydrodynamicsSpec::Model::paper;
  } else if (model == "mmg") {
    s.hydrodynamics.model = HydrodynamicsSpec::Model::mmg;
  } else {
    throw InputError(c.where, c.key,
                     "expected \"paper\" (Eq. 16-23) or \"mmg\" (the MMG standard method, MODEL.md section 14) "
                     "(got \"" + model + "\")" + at_line(n));
  }
}

void read_motion_mode(Scenario& s, const toml::node& n, const Context& c) {
  const std::string mode = read_string(n, c);
  if (mode == "free") {
    s.motion.mode = MotionSpec::Mode::free;
  } else if (mode == "towed") {
    s.motion.mode = MotionSpec::Mode::towed;
  } else {
    throw InputError(c.where, c.key, "expected \"free\" or \"towed\" (got \"" + mode + "\")" + at_line(n));
  }
}

const std::vector<Field<Scenario>>& scene_schema() {
  using S = Scenario;
  using I = IceProperties;
  using C = ControlSpec;
  static const std::vector<Field<S>> fields = [] {
    std::vector<Field<S>> f;
    f.push_back({"name", [](S& s, const toml::node& n, const Context& c) { s.name = read_string(n, c); }});
    f.push_back({"ship", read_ship_reference});
    f.push_back(number("ice.density", &S::ice, &I::density));
    f.push_back(number("ice.youngs_modulus", &S::ice, &I::youngs_modulus));
    f.push_back(number("ice.poisson_ratio", &S::ice, &I::poisson_ratio));
    f.push_back(number("ice.crushing_strength", &S::ice, &I::crushing_strength));
    f.push_back(number("ice.flexural_strength", &S::ice, &I::flexural_strength));
    f.push_back(number("ice.friction", &S::ice, &I::friction));
    f.push_back(number("ice.thickness", &S::ice, &I::thickness));
    f.push_back(number("ice.bending_cf", &S::ice, &I::bending_cf));
    f.push_back(number("ice.radius_cl", &S::ice, &I::radius_cl));
    f.push_back(number("ice.radius_cv", &S::ice, &I::radius_cv));
    f.push_back(number("ice.min_opening_angle_deg", &S::ice, &I::min_opening_angle, from_deg));
    f.push_back(number("ice.min_radius_fraction", &S::ice, &I::min_radius_fraction));
    f.push_back(number("ice.min_ramp_depth", &S::ice, &I::min_ramp_depth));
    f.push_back(number("ice.friction_smoothing_speed", &S::ice, &I::friction_smoothing_speed));
    // randomly varying ice (MODEL.md section 13)
    const auto field = [&f](const std::string& name, RandomFieldSpec IceVariability::*member) {
      f.push_back({"ice." + name + "_cov", [member](S& s, const toml::node& n, const Context& c) {
                     (s.ice.variability.*member).cov = read_number(n, c);
                   }});
      f.push_back({"ice." + name + "_correlation_length",
                   [member](S& s, const toml::node& n, const Context& c) {
                     (s.ice.variability.*member).correlation_length = read_number(n, c);
                   }});
    };
    field("thickness", &IceVariability::thickness);
    field("flexural_strength", &IceVariability::flexural_strength);
    field("crushing_strength", &IceVariability::crushing_strength);
    f.push_back({"ice.radius_factor_cov", [](S& s, const toml::node& n, const Context& c) {
                   s.ice.variability.radius_factor_cov = read_number(n, c);
                 }});
    f.push_back(number("water.density", &S::water, &WaterProperties::density));
    f.push_back(number("water.kinematic_viscosity", &S::water, &WaterProperties::kinematic_viscosity));
    f.push_back(number("water.gravity", &S::water, &WaterProperties::gravity));
    f.push_back(number("ice_sheet.node_spacing", &S::sheet, &IceSheetSpec::node_spacing));
    f.push_back(number("ice_sheet.edge_distance", &S::sheet, &IceSheetSpec::edge_distance));
    f.push_back(number("ice_sheet.edge_angle_deg", &S::sheet, &IceSheetSpec::edge_angle, from_deg));
    f.push_back(number("ice_sheet.half_width", &S::sheet, &IceSheetSpec::half_width));
    f.push_back(number("ice_sheet.forget_distance", &S::sheet, &IceSheetSpec::forget_distance));
    f.push_back(number("ice_sheet.forget_tolerance", &S::sheet, &IceSheetSpec::forget_tolerance));
    f.push_back(number("ice_sheet.edge_offset_range", &S::sheet, &IceSheetSpec::edge_offset_range));
    f.push_back(boolean("ice_sheet.open_water", &S::sheet, &IceSheetSpec::open_water));
    f.push_back(number("initial.x", &S::initial, &InitialState::x));
    f.push_back(number("initial.y", &S::initial, &InitialState::y));
    f.push_back(number("initial.heading_deg", &S::initial, &InitialState::heading, from_deg));
    f.push_back(number("initial.u", &S::initial, &InitialState::u));
    f.push_back(number("initial.v", &S::initial, &InitialState::v));
    f.push_back(number("initial.yaw_rate_degps", &S::initial, &InitialState::r, from_deg));
    f.push_back(number("controls.propulsion", &S::controls, &C::propulsion));
    f.push_back(number("controls.rudder_deg", &S::controls, &C::rudder, from_deg));
    f.push_back(number("controls.rudder_step_time", &S::controls, &C::rudder_step_time));
    f.push_back(number("controls.rudder_step_deg", &S::controls, &C::rudder_step_angle, from_deg));
    f.push_back(boolean("controls.autopilot", &S::controls, &C::autopilot));
    f.push_back(number("controls.autopilot_heading_deg", &S::controls, &C::autopilot_heading, from_deg));
    f.push_back(number("controls.autopilot_kp", &S::controls, &C::autopilot_kp));
    f.push_back(number("controls.autopilot_kd", &S::controls, &C::autopilot_kd));
    f.push_back(number("controls.zigzag_heading_deg", &S::controls, &C::zigzag_heading, from_deg));
    f.push_back({"motion.mode", read_motion_mode});
    f.push_back(number("motion.towed_speed", &S::motion, &MotionSpec::towed_speed));
    f.push_back({"hydrodynamics.model", read_hydrodynamics_model});
    f.push_back(number("stepper.dt", &S::stepper, &StepperOptions::dt));
    f.push_back(number("stepper.tolerance", &S::stepper, &StepperOptions::tolerance));
    f.push_back(integer("stepper.max_iterations", &S::stepper, &StepperOptions::max_iterations));
    f.push_back(boolean("stepper.coriolis", &S::stepper, &StepperOptions::coriolis));
    f.push_back(boolean("stepper.locate_breaks", &S::stepper, &StepperOptions::locate_breaks));
    f.push_back(number("stepper.break_tolerance", &S::stepper, &StepperOptions::break_tolerance));
    f.push_back(number("run.duration", &S::run, &RunOptions::duration));
    f.push_back(number("run.steady_from", &S::run, &RunOptions::steady_from));
    f.push_back(integer("run.record_every", &S::run, &RunOptions::record_every));
    f.push_back({"run.seed", [](S& s, const toml::node& n, const Context& c) { s.run.seed = read_int(n, c); }});
    f.push_back(number("reference.paper_surge_ice_force", &S::reference, &ReferenceValues::paper_surge_ice_force));
    f.push_back(number("reference.trials_surge_ice_force", &S::reference, &ReferenceValues::trials_surge_ice_force));
    return f;
  }();
  return fields;
}

// ---- keys ----------------------------------------------------------------

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

/// Levenshtein distance (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// A key without its unit suffix ("rudder.max_rate_degps" -> "rudder.max_rate").
std::string without_unit(const std::string& key) {
  for (const char* unit : {"_degps", "_deg", "_kn", "_kW", "_t"}) {
    const std::string u = unit;
    if (key.size() > u.size() && key.compare(key.size() - u.size(), u.size(), u) == 0)
      return key.substr(0, key.size() - u.size());
  }
  return key;
}

/// The valid key nearest to `key`: a valid key that is `key` with its unit
/// suffix wins ("ship.rudder.max_rate" -> "ship.rudder.max_rate_degps",
/// hostile round 2 item 14: it used to be "ship.rudder.area"), else the
/// least edit distance to a key with or without its unit.  A very long key
/// is compared by its first 200 characters (a 1 MB key took minutes).
std::string nearest(const std::string& key_in, const std::vector<std::string>& valid) {
  const std::string key = key_in.substr(0, 200);
  for (const auto& v : valid)
    if (without_unit(v) == key && v != key) return v;
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& v : valid) {
    const std::size_t d = std::min(edit_distance(key, v), edit_distance(key, without_unit(v)));
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  return best;
}

[[noreturn]] void unknown_key(const std::string& where, const std::string& key,
                              const std::vector<std::string>& valid, const std::string& line) {
  throw InputError(where, key, "unknown key" + line + "; did you mean '" + nearest(key, valid) + "'?");
}

template <class T>
std::vector<std::string> keys_of(const std::vector<Field<T>>& fields) {
  std::vector<std::string> k;
  k.reserve(fields.size());
  for (const auto& f : fields) k.push_back(f.key);
  return k;
}

template <class T>
const Field<T>* find_field(const std::vector<Field<T>>& fields, const std::string& key) {
  for (const auto& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}

/// true if some field lives under `prefix.`
template <class T>
bool is_section(const std::vector<Field<T>>& fields, const std::string& prefix) {
  const std::string p = prefix + ".";
  return std::any_of(fields.begin(), fields.end(),
                     [&](const Field<T>& f) { return f.key.compare(0, p.size(), p) == 0; });
}

/// Reads every key of `table` (under `prefix`) into `target`; refuses keys
/// that are not in the schema.  Records the keys seen.
template <class T>
void read_table(T& target, const toml::table& table, const std::vector<Field<T>>& fields,
                const std::string& prefix, const Context& file, std::vector<std::string>& seen) {
  for (auto&& [k, node] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const Field<T>* f = find_field(fields, key)) {
      f->read(target, node, Context{file.where, key, file.base_dir});
      seen.push_back(key);
    } else if (is_section(fields, key)) {
      const auto* sub = node.as_table();
      if (!sub) wrong_type(node, Context{file.where, key, file.base_dir}, "a table [" + key + "]");
      read_table(target, *sub, fields, key, file, seen);
    } else if (const auto* unknown = node.as_table(); unknown && !unknown->empty()) {
      // an unknown section: report its first key in full ("icee.thickness"),
      // so that the suggestion can be the key meant ("ice.thickness")
      read_table(target, *unknown, fields, key, file, seen);
    } else {
      unknown_key(file.where, key, keys_of(fields), at_line(node));
    }
  }
}

/// A value's two names: the key validate() uses and the key in the file.
struct KeyName {
  std::string si_key;
  std::string file_key;
};

template <class T>
void add_key_names(std::vector<KeyName>& names, const std::vector<Field<T>>& fields,
                   const std::string& si_prefix, const std::string& file_prefix) {
  for (const auto& f : fields) names.push_back({si_prefix + f.si_key, file_prefix + f.key});
}

const std::vector<KeyName>& ship_key_names() {
  static const std::vector<KeyName> names = [] {
    std::vector<KeyName> n;
    add_key_names(n, ship_schema(), "", "");
    return n;
  }();
  return names;
}

/// the scene's keys and the ship's as "ship.<key>", the name a --set uses;
/// Scenario::validate may name a ship value either way
const std::vector<KeyName>& scenario_key_names() {
  static const std::vector<KeyName> names = [] {
    std::vector<KeyName> n;
    add_key_names(n, scene_schema(), "", "");
    add_key_names(n, ship_schema(), "ship.", "ship.");
    add_key_names(n, ship_schema(), "", "ship.");
    return n;
  }();
  return names;
}

/// The validate() functions name a value by its struct member, in SI
/// ("propulsion.bollard_pull") where the file has a unit suffix
/// ("propulsion.bollard_pull_t"): report the key as the user writes it (the
/// message keeps its unit, e.g. "must be > 0 N").  Exact: each schema entry
/// records both names.  A key may name a whole section ("hull"): it becomes
/// the section as the file names it ("ship.hull" in a scene).
std::string file_key(const std::string& key, const std::vector<KeyName>& names) {
  if (key.empty()) return key;
  for (const auto& n : names)
    if (n.file_key == key) return key;
  for (const auto& n : names)
    if (n.si_key == key) return n.file_key;
  const std::string section = key + ".";
  for (const auto& n : names)
    if (n.file_key.compare(0, section.size(), section) == 0) return key;
  // a section of the ship named bare by Scenario::validate: "ship." + key
  for (const auto& n : names)
    if (n.si_key.compare(0, section.size(), section) == 0)
      return (n.file_key.rfind("ship.", 0) == 0 && key.rfind("ship.", 0) != 0 ? "ship." : "") + key;
  return key;
}

template <class Validate>
void validate_naming_file_keys(Validate&& validate, const std::vector<KeyName>& names) {
  try {
    validate();
  } catch (const InputError& e) {
    const std::string k = file_key(e.key(), names);
    if (k == e.key()) throw;
    throw InputError(e.where(), k, e.message());
  }
}

/// Parses a file; a syntax error names the file, line and column.
toml::table parse_text(const std::string& text, const std::string& path) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(path, "", "TOML syntax error at line " + std::to_string(at.line) + ", column " +
                                   std::to_string(at.column) + ": " + std::string(e.description()));
  }
}

toml::table parse_document(const std::string& path) { return parse_text(read_file(path, path, ""), path); }

/// [hull] mesh: slices the surface (hull_import.hpp, with the checks of
/// slice_hull_surface) and fills the waterline, the hull surface for
/// renderers and the dims and water_forces values the file leaves out.
void finish_hull_mesh(ShipModel& ship, const std::vector<std::string>& seen, const std::string& where) {
  const HullMeshSource& src = *ship.hull_mesh;
  require(!contains(seen, "hull.waterline"), where, "hull.waterline",
          "give either [hull] waterline or [hull] mesh, not both");
  require(contains(seen, "hull.mesh"), where, "hull.mesh",
          "missing: hull.draught, hull.spacing, hull.up and hull.scale need hull.mesh = \"FILE\"");
  require(contains(seen, "hull.draught"), where, "hull.draught",
          "missing: hull.mesh needs the draught, the waterline's height above the keel in m (hull.draught = T)");
  require(std::isfinite(src.draught) && src.draught > 0, where, "hull.draught",
          "must be > 0 m (got " + show(src.draught) + ")");
  require(std::isfinite(src.spacing) && src.spacing > 0, where, "hull.spacing",
          "must be > 0 m (got " + show(src.spacing) + ")");
  require(src.up == "z" || src.up == "y", where, "hull.up", "must be \"z\" or \"y\" (got \"" + src.up + "\")");
  require(std::isfinite(src.scale) && src.scale > 0, where, "hull.scale", "must be > 0 (got " + show(src.scale) + ")");
  HullSurfaceOptions opt;
  opt.draught_m = src.draught;
  opt.spacing_m = src.spacing;
  MeshReadOptions read;
  read.up = src.up;
  read.scale = src.scale;
  SurfaceMesh mesh;
  HullSection h;
  try {
    mesh = read_hull_mesh(src.path, read);
    h = slice_hull_surface(mesh, opt, src.path);
  } catch (const InputError& e) {
    // the ship file, its key, then the mesh's own message
    throw InputError(where, "hull.mesh", e.what());
  }
  ship.hull = Hull::make(h.waterline_B, h.slope_rad, where, "hull.mesh");
  for (auto& p : mesh.vertices_m) p.z() -= src.draught;   // B: z = 0 on the waterline
  ship.hull_surface_B = std::make_shared<const SurfaceMesh>(std::move(mesh));
  auto derive = [&](const char* key, double& target, double value) {
    if (!contains(seen, key)) target = value;
  };
  derive("dims.lpp", ship.dims.lpp, h.lpp_m);
  derive("dims.lwl", ship.dims.lwl, h.lwl_m);
  derive("dims.beam", ship.dims.beam, h.beam_m);
  derive("dims.draught", ship.dims.draught, src.draught);
  derive("dims.stem_angle_deg", ship.dims.stem_angle, h.stem_angle_rad);
  derive("dims.entrance_angle_deg", ship.dims.entrance_angle, h.entrance_angle_rad);
  derive("water_forces.draught", ship.water_forces.draught, src.draught);
  derive("water_forces.x_aft", ship.water_forces.x_aft, h.x_aft_m);
  derive("water_forces.x_fwd", ship.water_forces.x_fwd, h.x_fwd_m);
  derive("water_forces.wetted_surface", ship.water_forces.wetted_surface, h.wetted_surface_m2);
}

ShipModel ship_from_document(const toml::table& doc, const fs::path& path) {
  const std::string where = path.string();
  // a scene file where a ship file is wanted (e.g. `levelice lindqvist
  // scenes/transit.toml`): say so, rather than suggest a ship key for each
  // of its sections (issue 17 case 14)
  if (const auto* named = doc.get_as<std::string>("ship"))
    throw InputError(where, "ship",
                     "this is a scene file (it names its ship file, \"" + named->get() +
                         "\"); a ship file is wanted here, e.g. scenes/ships/tor_viking_ii.toml");
  ShipModel ship;
  ship.name = path.stem().string();
  ship.source = where;
  std::vector<std::string> seen;
  read_table(ship, doc, ship_schema(), "", Context{where, "", path.parent_path()}, seen);
  if (ship.hull_mesh) {
    finish_hull_mesh(ship, seen, where);
  } else {
    require(contains(seen, "hull.waterline"), where, "hull.waterline",
            "missing: a ship file needs [hull] waterline = [[x, y, slope_deg], ...] or [hull] mesh = \"FILE\" "
            "with draught = T");
  }
  validate_naming_file_keys([&] { ship.validate(where); }, ship_key_names());
  return ship;
}

ShipModel load_ship_file(const fs::path& path) { return ship_from_document(parse_document(path.string()), path); }

/// A `--set` value: TOML value syntax, or else the text as a string
/// (`as_string` tells which).
toml::table parse_value(const std::string& text, bool& as_string) {
  as_string = false;
  try {
    toml::table t = toml::parse("value = " + text, std::string_view("--set"));
    if (t.size() == 1 && t.contains("value")) return t;
  } catch (const toml::parse_error&) {
    // not a TOML value: fall through and take it as a string
  }
  as_string = true;
  toml::table t;
  t.insert("value", text);
  return t;
}

void set_node(Scenario& s, const std::string& key, const toml::node& node, const std::string& text, bool as_string);

/// Applies one key = value to `s` without validating.
void set_value(Scenario& s, const std::string& key, const std::string& text) {
  bool as_string = false;
  const toml::table holder = parse_value(text, as_string);
  set_node(s, key, *holder.get("value"), text, as_string);
}

/// Applies one key = node.  An inline table sets each of its keys under
/// `key` (--set 'ice={thickness=0.8, flexural_strength=500e3}', hostile
/// round 2 item 14), as the same table in a scene file would.
void set_node(Scenario& s, const std::string& key, const toml::node& node, const std::string& text, bool as_string) {
  const Context c{"--set", key, fs::path()};
  if (const auto* table = node.as_table()) {
    const bool field = key.rfind("ship.", 0) == 0 ? find_field(ship_schema(), key.substr(5)) != nullptr
                                                   : find_field(scene_schema(), key) != nullptr;
    if (!field) {
      if (table->empty())
        throw InputError("--set", key, "an empty table sets nothing: give key=value, e.g. ice.thickness=0.8");
      for (auto&& [k, sub] : *table) set_node(s, key + "." + std::string(k.str()), sub, text, false);
      return;
    }
  }
  const std::string ship_prefix = "ship.";
  const Field<ShipModel>* ship_field = nullptr;
  const Field<Scenario>* scene_field = nullptr;
  if (key.compare(0, ship_prefix.size(), ship_prefix) == 0)
    ship_field = find_field(ship_schema(), key.substr(ship_prefix.size()));
  else
    scene_field = find_field(scene_schema(), key);
  if (!ship_field && !scene_field) {
    // a section given a value that is not a table (hostile round 3: it used
    // to get the nearest key, e.g. "ice" -> 'name')
    const bool section = ship_prefix.size() < key.size() && key.compare(0, ship_prefix.size(), ship_prefix) == 0
                             ? is_section(ship_schema(), key.substr(ship_prefix.size()))
                             : is_section(scene_schema(), key);
    if (section)
      throw InputError("--set", key,
                       "is a section, not a value: set one of its keys (" + key + ".KEY=VALUE) or give an inline "
                       "table (" + key + "={KEY=VALUE, ...})" +
                           (as_string ? " ('" + text + "' is not a TOML value, so it was read as a string)" : ""));
    unknown_key("--set", key, scenario_keys(), "");
  }
  try {
    if (ship_field) {
      ship_field->read(s.ship, node, c);
      // an explicit ship calibration on the command line applies to this run
      if (key == "ship.ice_calibration.radius_cl") s.ice.radius_cl = s.ship.ice_calibration.radius_cl;
      if (key == "ship.ice_calibration.radius_cv") s.ice.radius_cv = s.ship.ice_calibration.radius_cv;
    } else
      scene_field->read(s, node, c);
  } catch (const InputError& e) {
    const bool type_error = e.message().find("got a string") != std::string::npos;
    if (!as_string || !type_error || e.where() != "--set") throw;
    throw InputError(e.where(), e.key(),
                     e.message() + " ('" + text + "' is not a TOML value, so it was read as a string)");
  }
}

/// Validates as coming from "--set", keeping the scenario's source.
void validate_override(Scenario& s) {
  const std::string source = std::move(s.source);
  s.source = "--set";
  try {
    validate_naming_file_keys([&] { s.validate(); }, scenario_key_names());
  } catch (...) {
    s.source = source;
    throw;
  }
  s.source = source;
}

}  // namespace

ShipModel load_ship(const std::string& path) { return load_ship_file(fs::path(path)); }

namespace {
Scenario scenario_from_document(const toml::table& doc, const std::string& path) {
  Scenario s;
  s.source = path;
  s.name = fs::path(path).stem().string();
  std::vector<std::string> seen;
  read_table(s, doc, scene_schema(), "", Context{path, "", fs::path(path).parent_path()}, seen);
  require(contains(seen, "ship"), path, "ship",
          "missing: a scene names its ship file, e.g. ship = \"ships/tor_viking_ii.toml\" "
          "(relative to the scene file)");
  // the ship's calibrated ice-model constants, unless the scene sets its own
  if (!contains(seen, "ice.radius_cl") && !std::isnan(s.ship.ice_calibration.radius_cl))
    s.ice.radius_cl = s.ship.ice_calibration.radius_cl;
  if (!contains(seen, "ice.radius_cv") && !std::isnan(s.ship.ice_calibration.radius_cv))
    s.ice.radius_cv = s.ship.ice_calibration.radius_cv;
  validate_naming_file_keys([&] { s.validate(); }, scenario_key_names());
  return s;
}
}  // namespace

Scenario load_scenario(const std::string& path) { return scenario_from_document(parse_document(path), path); }

ShipModel load_ship_text(const std::string& text, const std::string& name) {
  return ship_from_document(parse_text(text, name), fs::path(name));
}

Scenario load_scenario_text(const std::string& text, const std::string& name) {
  return scenario_from_document(parse_text(text, name), name);
}

void apply_override(Scenario& scenario, const std::string& dotted_key, const std::string& value) {
  Scenario trial = scenario;
  set_value(trial, dotted_key, value);
  validate_override(trial);
  scenario = std::move(trial);
}

void apply_overrides(Scenario& scenario, const std::vector<std::string>& assignments) {
  Scenario trial = scenario;
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set", a, "expected key=value, e.g. ice.thickness=0.8");
    auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t");
      const auto e = t.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    set_value(trial, trim(a.substr(0, eq)), trim(a.substr(eq + 1)));
  }
  validate_override(trial);
  scenario = std::move(trial);
}

std::vector<std::string> ship_keys() { return keys_of(ship_schema()); }

std::vector<std::string> scenario_keys() {
  std::vector<std::string> keys = keys_of(scene_schema());
  for (const auto& k : ship_keys()) keys.push_back("ship." + k);
  return keys;
}

std::string scenes_dir() {
  if (const char* env = std::getenv("LEVELICE_SCENES_DIR"); env && *env) return env;
  std::error_code ec;
  if (fs::is_regular_file(fs::path(LEVELICE_SCENES_DIR) / "transit.toml", ec)) return LEVELICE_SCENES_DIR;
  return LEVELICE_INSTALLED_SCENES_DIR;
}

std::string default_scene_path() { return scenes_dir() + "/transit.toml"; }

}  // namespace levelice
