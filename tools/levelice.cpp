// The `levelice` command: thin, it parses arguments and calls the layers.
//   levelice run [SCENE] [--out DIR] [--set key=value]... [--force]
//   levelice lindqvist [SHIP] --thickness H --speed V
// Exit codes: 0 success, 1 bad input (file, key, value, argument),
// 2 numerical trouble during a run, 3 I/O failure.
#include "levelice/engine/bullet_world.hpp"
#include "levelice/engine/recorder.hpp"
#include "levelice/error.hpp"
#include "levelice/ice/lindqvist.hpp"
#include "levelice/scenes/loader.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace levelice;
using json = nlohmann::ordered_json;

namespace {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Writes through a temporary name and renames when complete, so that an
// interrupted run never leaves a file that looks whole.
class AtomicFile {
 public:
  explicit AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".partial") {
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw IoError("cannot write " + tmp_.string());
  }
  std::ofstream& stream() { return out_; }
  void commit() {
    out_.close();
    if (!out_) throw IoError("writing " + tmp_.string() + " failed");
    fs::rename(tmp_, path_);
  }

 private:
  fs::path path_, tmp_;
  std::ofstream out_;
};

int cmd_run(const std::string& scene_path, std::string out_dir, const std::vector<std::string>& sets,
            bool force) {
  Scenario sc = load_scenario(scene_path);
  apply_overrides(sc, sets);
  if (out_dir.empty()) out_dir = "out/" + sc.name;
  const fs::path dir(out_dir);
  if (fs::exists(dir / "summary.json") || fs::exists(dir / "timeseries.csv")) {
    if (!force)
      throw InputError("--out", out_dir,
                       "already holds results (summary.json or timeseries.csv); use --force to "
                       "replace them");
  }
  fs::create_directories(dir);
  fs::remove(dir / "summary.json");

  const auto wall0 = std::chrono::steady_clock::now();
  StandaloneWorld world(sc);
  ShipSimulation& sim = world.simulation();
  AtomicFile csv(dir / "timeseries.csv");
  TimeSeriesWriter writer(csv.stream());
  writer.header();
  writer.row(sim);
  SteadyAccumulator steady(sc.run.steady_from);
  const long steps = std::lround(sc.run.duration / sc.stepper.dt);
  const bool progress = isatty(2);
  std::string stopped_reason;
  int rc = 0;
  double last_print = 0;
  try {
    for (long k = 1; k <= steps; ++k) {
      world.step();
      if (k % sc.run.record_every == 0) writer.row(sim);
      steady.add(sim);
      sim.take_breaks();
      if (progress) {
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        if (w - last_print > 0.5) {
          last_print = w;
          std::fprintf(stderr, "\r%s: t = %.1f / %.1f s, u = %.2f m/s, %ld breaks  ", sc.name.c_str(),
                       sim.time(), sc.run.duration, sim.state().nu(0), sim.counters().breaks);
        }
      }
    }
  } catch (const NumericalError& e) {
    stopped_reason = e.what();
    rc = 2;
  }
  if (progress) std::fprintf(stderr, "\r%*s\r", 70, "");
  csv.commit();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const SteadyStatistics st = steady.result();
  const RunCounters& c = sim.counters();
  const LindqvistResult lq = lindqvist(lindqvist_hull(sc.ship), sc.ice, sc.water, st.surge_speed);
  json j;
  j["scene"] = sc.name;
  j["source"] = sc.source;
  j["complete"] = rc == 0;
  if (rc) j["stopped"] = stopped_reason;
  j["ice_thickness_m"] = sc.ice.thickness;
  j["steady_window_s"] = {st.window_start, st.window_end};
  j["ice_resistance_N"] = st.ice_resistance;
  j["ice_resistance_std_N"] = st.ice_resistance_std;
  j["breaking_resistance_N"] = st.breaking_resistance;
  j["displacing_resistance_N"] = st.displacing_resistance;
  j["mean_surge_speed_mps"] = st.surge_speed;
  j["mean_surge_speed_kn"] = st.surge_speed * 3600.0 / 1852.0;
  j["mean_sway_speed_mps"] = st.sway_speed;
  j["mean_yaw_rate_radps"] = st.yaw_rate;
  j["mean_net_thrust_N"] = st.net_thrust;
  j["mean_total_surge_force_N"] = st.total_surge_force;
  j["mean_ice_sway_force_N"] = st.ice_sway_force;
  j["mean_ice_yaw_moment_Nm"] = st.ice_yaw_moment;
  j["turning_diameter_m"] = finite_or_null(st.turning_diameter);
  j["heading_change_deg"] = st.heading_change * 180.0 / std::numbers::pi;
  j["lindqvist_resistance_N"] = lq.total;
  j["lindqvist_breaking_N"] = lq.breaking_with_speed;
  j["lindqvist_submersion_N"] = lq.submersion_with_speed;
  j["final_speed_mps"] = sim.state().nu(0);
  j["breaks"] = c.breaks;
  j["steps"] = c.steps;
  j["mean_iterations"] = c.steps ? static_cast<double>(c.iterations) / static_cast<double>(c.steps) : 0.0;
  j["nonconverged_steps"] = c.nonconverged_steps;
  j["located_breaks"] = c.located_breaks;
  j["edge_conflicts"] = c.far_conflicts;
  j["ice_nodes"] = sim.ice()->edge().node_count();
  j["simulated_time_s"] = sim.time();
  j["wall_time_s"] = wall;
  j["real_time_factor"] = wall > 0 ? sim.time() / wall : 0.0;
  AtomicFile sum(dir / "summary.json");
  sum.stream() << j.dump(2) << '\n';
  sum.commit();
  std::cout << "ice resistance " << std::lround(st.ice_resistance / 1e3) << " kN at "
            << format_number(std::round(st.surge_speed * 1000) / 1000) << " m/s over ["
            << st.window_start << ", " << st.window_end << "] s (Lindqvist "
            << std::lround(lq.total / 1e3) << " kN); icebreaking " << std::lround(st.breaking_resistance / 1e3)
            << " kN (Lindqvist crushing + bending " << std::lround(lq.breaking_with_speed / 1e3) << " kN); "
            << c.breaks << " breaks; "
            << c.nonconverged_steps << " non-converged steps; wrote " << (dir / "summary.json").string()
            << "\n";
  if (rc) std::cerr << "levelice: " << stopped_reason << "\n";
  return rc;
}

int cmd_lindqvist(const std::string& ship_path, double thickness, double speed) {
  const ShipModel ship = load_ship(ship_path);
  IceProperties ice;
  ice.thickness = thickness;
  ice.validate("--thickness");
  require(std::isfinite(speed) && speed >= 0, "--speed", "", "must be >= 0 m/s");
  const WaterProperties water;
  const LindqvistHull h = lindqvist_hull(ship);
  const LindqvistResult r = lindqvist(h, ice, water, speed);
  json j;
  j["inputs"] = {{"ship", ship_path},           {"L_m", h.length},
                 {"B_m", h.beam},               {"T_m", h.draught},
                 {"stem_angle_deg", h.stem_angle * 180 / std::numbers::pi},
                 {"entrance_angle_deg", h.entrance_angle * 180 / std::numbers::pi},
                 {"psi_deg", r.psi * 180 / std::numbers::pi},
                 {"thickness_m", thickness},   {"speed_mps", speed},
                 {"mu", ice.friction},          {"sigma_f_Pa", ice.flexural_strength},
                 {"E_Pa", ice.youngs_modulus},  {"nu", ice.poisson_ratio},
                 {"rho_w_kgpm3", water.density}, {"rho_i_kgpm3", ice.density},
                 {"g_mps2", water.gravity}};
  j["crushing_N"] = r.crushing;
  j["bending_N"] = r.bending;
  j["submersion_N"] = r.submersion;
  j["breaking_with_speed_N"] = r.breaking_with_speed;
  j["submersion_with_speed_N"] = r.submersion_with_speed;
  j["total_N"] = r.total;
  std::cout << j.dump(2) << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"levelice: ship performance in level ice (Su, Riska & Moan 2010) on Bullet"};
  app.require_subcommand(1);
  std::string scene, out, ship;
  std::vector<std::string> sets;
  bool force = false;
  double thickness = 0, speed = 0;
  auto* run = app.add_subcommand("run", "run one scene; writes DIR/timeseries.csv and DIR/summary.json");
  run->add_option("scene", scene, "scene file (default: the Tor Viking II transit in 0.6 m ice)");
  run->add_option("--out", out, "output folder (default: out/<scene name>)");
  run->add_option("--set", sets, "override a scene value by its dotted key, e.g. ice.thickness=0.8");
  run->add_flag("--force", force, "replace results already in the output folder");
  auto* lq = app.add_subcommand("lindqvist", "Lindqvist's (1989) ice resistance, as JSON with every input");
  lq->add_option("ship", ship, "ship file (default: Tor Viking II)");
  lq->add_option("--thickness", thickness, "ice thickness, m")->required();
  lq->add_option("--speed", speed, "ship speed, m/s")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    if (*run) return cmd_run(scene.empty() ? default_scene_path() : scene, out, sets, force);
    if (*lq)
      return cmd_lindqvist(ship.empty() ? std::string(LEVELICE_SCENES_DIR) + "/ships/tor_viking_ii.toml" : ship,
                           thickness, speed);
  } catch (const InputError& e) {
    std::cerr << "levelice: " << e.what() << "\n";
    return 1;
  } catch (const IoError& e) {
    std::cerr << "levelice: " << e.what() << "\n";
    return 3;
  } catch (const fs::filesystem_error& e) {
    std::cerr << "levelice: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
