// levelice-bench: how fast levelice runs, case by case (issue 8).
//
//   build/bin/levelice-bench [--quick] [--cases a,b,...] [--csv FILE] [--note TEXT]
//
// Each case is a scene file loaded with load_scenario and changed with
// apply_overrides (so the scene defaults -- node spacing, dt, Cl, Cv -- are
// the files', never this program's), run by levelice::run (engine/run.hpp)
// through the StandaloneWorld as `levelice run` runs it, with the time
// series written into a stream that counts and drops the bytes.  The step
// and recording times are the run's own (RunProgress).  Printed per case:
// real-time factor (simulated s per wall s), wall time per step and per
// force evaluation, force evaluations (Newmark iterations) per step, contact
// nodes and zones per step, peak memory, and the per-stage times of
// ShipSimulation::profile() in microseconds per step.  The long transit
// gives the scaling figures of one run (per-step cost at 600 s over 60 s)
// and the resident memory at points in the run.  Not a test: nothing here
// passes or fails; the numbers depend on the machine and its load.
#include "levelice/engine/recorder.hpp"
#include "levelice/engine/run.hpp"
#include "levelice/error.hpp"
#include "levelice/scenes/loader.hpp"

#include <CLI/CLI.hpp>

#include <malloc.h>
#include <sys/utsname.h>
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define LEVELICE_BENCH_TOGGLE_COLLECT() CALLGRIND_TOGGLE_COLLECT
#else
#define LEVELICE_BENCH_TOGGLE_COLLECT() ((void)0)
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

using namespace levelice;

namespace {

using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------- machine

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  return "unknown";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Resident memory of this process from /proc/self/status, MB (VmRSS, VmHWM).
double status_mb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::stod(line.substr(k.size())) / 1024.0;  // kB
  return std::nan("");
}
double rss_mb() { return status_mb("VmRSS"); }
double peak_rss_mb() { return status_mb("VmHWM"); }

// Resets the peak (VmHWM) to the current RSS (Linux >= 4.0); false if refused.
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

// A stream buffer that counts the bytes written and keeps none.
class CountingBuffer : public std::streambuf {
 public:
  std::size_t bytes = 0;

 protected:
  int_type overflow(int_type c) override {
    ++bytes;
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char*, std::streamsize n) override {
    bytes += static_cast<std::size_t>(n);
    return n;
  }
};

// ------------------------------------------------------------------- cases

struct Case {
  std::string name, scene;
  std::vector<std::string> sets;   // --set assignments on top of the file
  std::vector<double> checkpoints; // simulated times at which cost and RSS are sampled
};

struct Checkpoint {
  double t = 0;
  long steps = 0;
  double wall_s = 0;     // cumulative, stepping + recording
  double rss_mb = 0;
  std::size_t ice_nodes = 0, pool = 0;
};

struct Result {
  Case c;
  double node_spacing = 0, dt = 0, duration = 0;
  long steps = 0;
  double wall_s = 0;       // stepping + recording
  double world_s = 0;      // StandaloneWorld::step (Bullet + ShipSimulation::step)
  double record_s = 0;     // time series row, steady statistics
  StepProfile prof;
  long breaks = 0, nonconverged = 0;
  std::size_t ice_nodes = 0;
  double peak_mb = 0, rss_end_mb = 0;
  bool peak_reset = false;
  std::size_t csv_bytes = 0;
  std::vector<Checkpoint> points;
  std::string error;

  double per_step(double s) const { return steps ? 1e6 * s / static_cast<double>(steps) : 0; }
  double rtf() const { return wall_s > 0 ? duration / wall_s : 0; }
  double us_per_step() const { return per_step(wall_s); }
  double us_per_eval() const {
    return prof.evaluations ? 1e6 * world_s / static_cast<double>(prof.evaluations) : 0;
  }
  double evals_per_step() const {
    return steps ? static_cast<double>(prof.evaluations) / static_cast<double>(steps) : 0;
  }
};

// Instruction counts of a window of a run (callgrind started with
// --collect-atstart=no): collection is toggled on at collect_from (s).
struct Collect { double from = -1; };

// What run_case watches of the run: the stage clock, the callgrind window
// and the checkpoints (cost and resident memory at simulated times).
class BenchObserver final : public RunObserver {
 public:
  BenchObserver(const Case& c, Result& r, bool timing, const Collect& collect, double dt)
      : c_(c), r_(r), timing_(timing), collect_(collect), dt_(dt) {}
  bool collecting() const { return collecting_; }

  void on_start(ShipSimulation& sim) override {
    sim.set_timing(timing_);
    collect_from_here(sim);
  }
  // called after every step (RunSettings::progress_interval_s = 0)
  void on_progress(const ShipSimulation& sim, const RunProgress& p) override {
    r_.steps = p.step;
    while (next_point_ < c_.checkpoints.size() && sim.time() >= c_.checkpoints[next_point_] - 0.5 * dt_) {
      Checkpoint cp;
      cp.t = sim.time();
      cp.steps = p.step;
      cp.wall_s = p.step_wall_s + p.record_wall_s;
      cp.rss_mb = rss_mb();
      cp.ice_nodes = sim.ice()->edge().node_count();
      cp.pool = sim.ice()->edge().pool_size();
      r_.points.push_back(cp);
      ++next_point_;
    }
    collect_from_here(sim);   // before the next step
  }

 private:
  void collect_from_here(const ShipSimulation& sim) {
    if (!collecting_ && collect_.from >= 0 && sim.time() >= collect_.from - 0.5 * dt_) {
      LEVELICE_BENCH_TOGGLE_COLLECT();
      collecting_ = true;
    }
  }

  const Case& c_;
  Result& r_;
  bool timing_;
  Collect collect_;
  double dt_;
  std::size_t next_point_ = 0;
  bool collecting_ = false;
};

Result run_case(const Case& c, bool timing, const Collect& collect = {}) {
  Result r;
  r.c = c;
  Scenario sc = load_scenario(c.scene);
  apply_overrides(sc, c.sets);
  r.node_spacing = sc.sheet.node_spacing;
  r.dt = sc.stepper.dt;
  r.duration = sc.run.duration;

  malloc_trim(0);
  r.peak_reset = reset_peak_rss();
  CountingBuffer sink;
  std::ostream out(&sink);
  RunSettings settings;
  settings.timeseries = &out;
  settings.bullet_world = true;
  settings.progress_interval_s = 0;
  BenchObserver observer(c, r, timing, collect, sc.stepper.dt);
  const RunResult run_result = run(sc, settings, &observer);
  if (observer.collecting()) LEVELICE_BENCH_TOGGLE_COLLECT();
  if (run_result.end == RunEnd::numerical_error) r.error = run_result.stopped;
  r.world_s = run_result.step_wall_s;
  r.record_s = run_result.record_wall_s;
  r.wall_s = r.world_s + r.record_s;
  r.duration = run_result.simulated_time_s;
  r.prof = run_result.profile;
  r.breaks = run_result.counters.breaks;
  r.nonconverged = run_result.counters.nonconverged_steps;
  r.ice_nodes = run_result.ice_nodes;
  r.peak_mb = peak_rss_mb();
  r.rss_end_mb = rss_mb();
  r.csv_bytes = sink.bytes;
  return r;
}

// ------------------------------------------------------------------ output

struct Stages {
  double refine, contacts, loads, iterate_rest, commit, step_rest, bullet, record;
};

Stages stages(const Result& r) {
  const StepProfile& p = r.prof;
  Stages s;
  s.refine = r.per_step(p.ice.refine_s);
  s.contacts = r.per_step(p.ice.contacts_s);
  s.loads = r.per_step(p.ice.loads_s);
  s.iterate_rest = r.per_step(p.iterate_s + p.reevaluate_s - p.ice.contacts_s - p.ice.loads_s);
  s.commit = r.per_step(p.ice.commit_s);
  s.step_rest = r.per_step(p.step_s - p.ice.refine_s - p.iterate_s - p.reevaluate_s - p.ice.commit_s);
  s.bullet = r.per_step(r.world_s - p.step_s);
  s.record = r.per_step(r.record_s);
  return s;
}

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string scene_name(const std::string& path) {
  return "scenes/" + std::filesystem::path(path).filename().string();
}

std::string csv_quote(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return o + "\"";
}

double ratio_at(const Result& r, double t_num, double t_den) {
  const Checkpoint *a = nullptr, *b = nullptr;
  for (const Checkpoint& p : r.points) {
    if (std::abs(p.t - t_num) < 1e-6 * t_num + r.dt) a = &p;
    if (std::abs(p.t - t_den) < 1e-6 * t_den + r.dt) b = &p;
  }
  if (!a || !b || !a->steps || !b->steps) return std::nan("");
  return (a->wall_s / static_cast<double>(a->steps)) / (b->wall_s / static_cast<double>(b->steps));
}

// per-step cost over the window (t0, t1] of the checkpoints, us
double window_cost(const Result& r, double t0, double t1) {
  const Checkpoint *a = nullptr, *b = nullptr;
  for (const Checkpoint& p : r.points) {
    if (std::abs(p.t - t0) < r.dt) a = &p;
    if (std::abs(p.t - t1) < r.dt) b = &p;
  }
  const double w0 = a ? a->wall_s : 0.0;
  const long s0 = a ? a->steps : 0;
  if ((t0 > 0 && !a) || !b || b->steps <= s0) return std::nan("");
  return 1e6 * (b->wall_s - w0) / static_cast<double>(b->steps - s0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"levelice-bench: speed and memory of levelice, case by case (not a test)"};
  bool quick = false, no_timing = false;
  std::string cases_arg, csv_path, memory_csv, note, scenes_dir = LEVELICE_SCENES_DIR;
  double long_duration = 3600, duration = -1;
  Collect collect;
  app.add_flag("--quick", quick, "short runs (a few minutes in all at the current speed)");
  app.add_option("--cases", cases_arg,
                 "comma-separated subset of: transit-long, transit, transit-d50, transit-d100, "
                 "turning, towed (default: all)");
  app.add_option("--csv", csv_path, "also write the results to this CSV file");
  app.add_option("--memory-csv", memory_csv,
                 "write the long transit's cost and resident memory at points in the run here");
  app.add_option("--note", note, "a note stored with the results (e.g. the machine's load)");
  app.add_option("--scenes", scenes_dir, "folder of the scene files")->capture_default_str();
  app.add_option("--long-duration", long_duration, "simulated time of the long transit, s")
      ->capture_default_str();
  app.add_option("--duration", duration, "simulated time of every chosen case, s (default: the "
                 "scene's; --quick: shorter)");
  app.add_option("--collect-from", collect.from,
                 "under `valgrind --tool=callgrind --collect-atstart=no`: count instructions "
                 "from this simulated time (s) to the end of each case");
  app.add_flag("--no-timing", no_timing, "turn the per-stage clock off (to measure its cost)");
  CLI11_PARSE(app, argc, argv);

  const std::string transit = scenes_dir + "/transit.toml";
  const std::string turning = scenes_dir + "/turning.toml";
  const std::string towed = scenes_dir + "/towed.toml";
  double default_spacing = 0;
  try {
    default_spacing = load_scenario(transit).sheet.node_spacing;
  } catch (const InputError& e) {
    std::cerr << "levelice-bench: " << e.what() << "\n";
    return 1;
  }

  // the cases; durations are the scene files' unless --quick
  const double long_t = quick ? 600.0 : long_duration;
  std::vector<double> long_points;
  for (double t : {60.0, 120.0, 300.0, 540.0, 600.0, 900.0, 1200.0, 1500.0, 1800.0, 2100.0,
                   2400.0, 2700.0, 3000.0, 3300.0, 3540.0, 3600.0})
    if (t <= long_t + 1e-9) long_points.push_back(t);
  if (long_points.empty() || long_points.back() < long_t - 1e-9) long_points.push_back(long_t);
  auto dur = [&](double d) { return std::vector<std::string>{"run.duration=" + num(d, 3), "run.steady_from=0"}; };
  auto with = [](std::vector<std::string> a, const std::string& b) { a.push_back(b); return a; };
  std::vector<Case> all;
  all.push_back({"transit-long", transit, dur(long_t), long_points});
  const std::vector<std::string> transit_sets = quick ? dur(60) : std::vector<std::string>{};
  all.push_back({"transit", transit, transit_sets, {}});
  all.push_back({"transit-d50", transit, with(transit_sets, "ice_sheet.node_spacing=0.05"), {}});
  if (std::abs(default_spacing - 0.1) > 1e-12)
    all.push_back({"transit-d100", transit, with(transit_sets, "ice_sheet.node_spacing=0.1"), {}});
  all.push_back({"turning", turning,
                 quick ? std::vector<std::string>{"run.duration=150", "run.steady_from=120"}
                       : std::vector<std::string>{},
                 {}});
  all.push_back({"towed", towed, quick ? dur(20) : std::vector<std::string>{}, {}});

  std::vector<Case> chosen;
  if (cases_arg.empty()) {
    chosen = all;
  } else {
    std::stringstream ss(cases_arg);
    std::string name;
    while (std::getline(ss, name, ',')) {
      bool found = false;
      for (const Case& c : all)
        if (c.name == name) { chosen.push_back(c); found = true; }
      if (!found && name == "transit-d100")  // asked for although it is the default
        { chosen.push_back({"transit-d100", transit, with(transit_sets, "ice_sheet.node_spacing=0.1"), {}}); found = true; }
      if (!found) {
        std::cerr << "levelice-bench: --cases: unknown case \"" << name << "\"\n";
        return 1;
      }
    }
  }

  const std::string cpu = cpu_model();
  const unsigned cores = std::thread::hardware_concurrency();
  const std::string date = utc_now();
  const std::string load0 = load_average();
  utsname un{};
  uname(&un);
  std::cout << "levelice-bench  " << date << "\n  cpu: " << cpu << " (" << cores
            << " logical cores), " << un.sysname << " " << un.release << "\n  load average at start: "
            << load0 << (note.empty() ? "" : "\n  note: " + note) << "\n  stage clock: "
            << (no_timing ? "off" : "on") << "\n\n";

  std::vector<Result> results;
  for (const Case& c : chosen) {
    std::cout << "running " << c.name << " (" << c.scene;
    for (const auto& s : c.sets) std::cout << " --set " << s;
    std::cout << ") ..." << std::flush;
    try {
      Case run = c;
      if (duration > 0) run.sets.push_back("run.duration=" + num(duration, 3));
      if (duration > 0) run.sets.push_back("run.steady_from=0");
      results.push_back(run_case(run, !no_timing, collect));
    } catch (const InputError& e) {
      std::cerr << "\nlevelice-bench: " << e.what() << "\n";
      return 1;
    }
    const Result& r = results.back();
    std::cout << " " << num(r.wall_s, 2) << " s wall, " << num(r.rtf(), 1) << "x real time"
              << (r.error.empty() ? "" : "  [stopped: " + r.error + "]") << "\n";
  }
  const std::string load1 = load_average();

  std::cout << "\n" << std::string(118, '-') << "\n";
  std::printf("%-13s %6s %7s %8s %9s %9s %9s %7s %9s %7s %8s %8s\n", "case", "dt[ms]", "D[mm]",
              "sim[s]", "RTF[x]", "us/step", "us/eval", "eval/st", "contacts", "zones",
              "breaks", "peakMB");
  for (const Result& r : results)
    std::printf("%-13s %6.2f %7.1f %8.1f %9.1f %9.2f %9.2f %7.3f %9.1f %7.2f %8ld %8.1f\n",
                r.c.name.c_str(), 1e3 * r.dt, 1e3 * r.node_spacing, r.duration, r.rtf(),
                r.us_per_step(), r.us_per_eval(), r.evals_per_step(),
                r.steps ? static_cast<double>(r.prof.contact_nodes) / static_cast<double>(r.steps) : 0,
                r.steps ? static_cast<double>(r.prof.zones) / static_cast<double>(r.steps) : 0,
                r.breaks, r.peak_mb);
  std::cout << "\nper-stage wall time, us per step (ShipSimulation::profile; record: time series "
               "row + steady statistics)\n";
  std::printf("%-13s %8s %9s %8s %9s %8s %8s %8s %8s %12s %9s\n", "case", "refine", "contacts",
              "loads", "newmark+", "commit", "step+", "bullet", "record", "tested/eval", "repeats");
  for (const Result& r : results) {
    const Stages s = stages(r);
    const double evals = static_cast<double>(r.prof.ice.evaluations);
    std::printf("%-13s %8.2f %9.2f %8.2f %9.2f %8.2f %8.2f %8.2f %8.2f %12.1f %9.3f\n",
                r.c.name.c_str(), s.refine, s.contacts, s.loads, s.iterate_rest, s.commit,
                s.step_rest, s.bullet, s.record,
                evals > 0 ? static_cast<double>(r.prof.ice.tested_nodes) / evals : 0,
                evals > 0 ? static_cast<double>(r.prof.ice.repeated_searches) / evals : 0);
  }
  std::cout << "  repeats: the share of contact searches that took the last search's nodes untested;\n";
  std::cout << "  newmark+: the iterations less their contacts and loads (Newmark update, other "
               "forces);\n  step+: controls, checks; bullet: stepSimulation around the step.\n";

  // scaling figures of one run
  double r600 = std::nan(""), rdelta = std::nan(""), rlast = std::nan("");
  for (const Result& r : results)
    if (r.c.name == "transit-long") {
      std::cout << "\nlong transit: cost and resident memory at points in the run\n";
      std::printf("%9s %10s %12s %10s %10s %10s\n", "t[s]", "steps", "us/step(cum)", "RSS[MB]",
                  "ice nodes", "node pool");
      for (const Checkpoint& p : r.points)
        std::printf("%9.1f %10ld %12.2f %10.1f %10zu %10zu\n", p.t, p.steps,
                    1e6 * p.wall_s / static_cast<double>(p.steps), p.rss_mb, p.ice_nodes, p.pool);
      r600 = ratio_at(r, 600, 60);
      rlast = window_cost(r, 540, 600) / window_cost(r, 0, 60);
      std::cout << "  peak RSS " << num(r.peak_mb, 1) << " MB"
                << (r.peak_reset ? "" : " (peak not reset: includes earlier cases)") << "\n";
    }
  const Result *d50 = nullptr, *d100 = nullptr;
  for (const Result& r : results) {
    if (r.c.name == "transit-d50") d50 = &r;
    if (r.c.name == "transit-d100" || (r.c.name == "transit" && std::abs(r.node_spacing - 0.1) < 1e-12))
      d100 = &r;
  }
  if (d50 && d100) rdelta = d50->us_per_step() / d100->us_per_step();
  std::cout << "\nscaling (ratios of per-step cost within this run)\n"
            << "  600 s / 60 s transit (mean per step over each):   " << num(r600, 3) << "\n"
            << "  steps 540-600 s / steps 0-60 s of the same run:   " << num(rlast, 3) << "\n"
            << "  node spacing 50 mm / 100 mm:                      " << num(rdelta, 3) << "\n"
            << "  sweep --jobs 2 / --jobs 1: measured by `levelice hv` (not this program)\n";

  if (!csv_path.empty()) {
    std::ofstream f(csv_path);
    if (!f) {
      std::cerr << "levelice-bench: --csv: cannot write " << csv_path << "\n";
      return 3;
    }
    f << "case,scene,sets,dt_s,node_spacing_m,simulated_s,steps,wall_s,real_time_factor,"
         "us_per_step,us_per_eval,evals_per_step,contact_nodes_per_step,zones_per_step,"
         "tested_nodes_per_eval,cache_rebuilds_per_step,breaks,nonconverged,ice_nodes,peak_rss_mb,"
         "refine_us,contacts_us,loads_us,newmark_rest_us,commit_us,step_rest_us,bullet_us,record_us,"
         "ratio_600_60,ratio_d50_d100,date,cpu,cores,load_start,load_end,stage_clock,note\n";
    for (const Result& r : results) {
      const Stages s = stages(r);
      std::string sets;
      for (const auto& x : r.c.sets) sets += (sets.empty() ? "" : " ") + x;
      f << r.c.name << "," << csv_quote(scene_name(r.c.scene)) << "," << csv_quote(sets) << ","
        << num(r.dt, 6) << "," << num(r.node_spacing, 4) << "," << num(r.duration, 3) << ","
        << r.steps << "," << num(r.wall_s, 4) << "," << num(r.rtf(), 2) << ","
        << num(r.us_per_step(), 3) << "," << num(r.us_per_eval(), 3) << ","
        << num(r.evals_per_step(), 4) << ","
        << num(r.steps ? static_cast<double>(r.prof.contact_nodes) / static_cast<double>(r.steps) : 0, 2) << ","
        << num(r.steps ? static_cast<double>(r.prof.zones) / static_cast<double>(r.steps) : 0, 3) << ","
        << num(r.prof.ice.evaluations ? static_cast<double>(r.prof.ice.tested_nodes) /
                                            static_cast<double>(r.prof.ice.evaluations) : 0, 1) << ","
        << num(r.steps ? static_cast<double>(r.prof.ice.cache_rebuilds) / static_cast<double>(r.steps) : 0, 4) << ","
        << r.breaks << "," << r.nonconverged << "," << r.ice_nodes << "," << num(r.peak_mb, 1) << ","
        << num(s.refine) << "," << num(s.contacts) << "," << num(s.loads) << ","
        << num(s.iterate_rest) << "," << num(s.commit) << "," << num(s.step_rest) << ","
        << num(s.bullet) << "," << num(s.record) << ","
        << (r.c.name == "transit-long" ? num(r600, 3) : "") << ","
        << ((d50 && &r == d50) ? num(rdelta, 3) : "") << "," << date << "," << csv_quote(cpu)
        << "," << cores << "," << csv_quote(load0) << "," << csv_quote(load1) << ","
        << (no_timing ? "off" : "on") << "," << csv_quote(note) << "\n";
    }
    std::cout << "\nwrote " << csv_path << "\n";
  }
  if (!memory_csv.empty()) {
    std::ofstream f(memory_csv);
    if (!f) {
      std::cerr << "levelice-bench: --memory-csv: cannot write " << memory_csv << "\n";
      return 3;
    }
    f << "case,t_s,steps,wall_s,us_per_step_cumulative,rss_mb,ice_nodes,node_pool,date,cpu,cores,"
         "load_start,note\n";
    for (const Result& r : results)
      for (const Checkpoint& p : r.points)
        f << r.c.name << "," << num(p.t, 3) << "," << p.steps << "," << num(p.wall_s, 4) << ","
          << num(1e6 * p.wall_s / static_cast<double>(p.steps), 3) << "," << num(p.rss_mb, 1)
          << "," << p.ice_nodes << "," << p.pool << "," << date << "," << csv_quote(cpu) << ","
          << cores << "," << csv_quote(load0) << "," << csv_quote(note) << "\n";
    std::cout << "wrote " << memory_csv << "\n";
  }
  return 0;
}
