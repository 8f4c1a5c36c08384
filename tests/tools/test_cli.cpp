// The `levelice` command end to end: determinism, outputs, bad input.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;

namespace {
const std::string kBin = std::string(LEVELICE_BINARY_DIR) + "/bin/levelice";
const std::string kScenes = std::string(LEVELICE_SOURCE_DIR) + "/scenes";

struct Result { int code; std::string err; };

Result run(const std::string& args) {
  const fs::path err = fs::temp_directory_path() / "levelice_test_stderr.txt";
  const std::string cmd = kBin + " " + args + " >/dev/null 2>" + err.string();
  const int st = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("levelice_cli_" + name);
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST_CASE("two runs of the same scene write byte-identical time series", "[cli][determinism]") {
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b");
  const std::string args = kScenes + "/transit.toml --set run.duration=6 --set run.steady_from=1 --out ";
  REQUIRE(run("run " + args + a.string()).code == 0);
  REQUIRE(run("run " + args + b.string()).code == 0);
  const std::string ta = slurp(a / "timeseries.csv"), tb = slurp(b / "timeseries.csv");
  CHECK(ta.size() > 100000);
  CHECK(ta == tb);
  CHECK(fs::exists(a / "summary.json"));
  CHECK_FALSE(fs::exists(a / "timeseries.csv.partial"));
}

TEST_CASE("the towed demo breaks ice periodically", "[cli][towed]") {
  const fs::path d = fresh_dir("towed");
  REQUIRE(run("run " + kScenes + "/towed.toml --set run.duration=20 --out " + d.string()).code == 0);
  std::ifstream in(d / "timeseries.csv");
  std::string line;
  std::getline(in, line);
  // column of F1_brk
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  const auto it = std::find(cols.begin(), cols.end(), "F1_brk[N]");
  REQUIRE(it != cols.end());
  const auto col = static_cast<std::size_t>(it - cols.begin());
  std::vector<double> f;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    for (std::size_t i = 0; i <= col; ++i) std::getline(ss, c, ',');
    f.push_back(-std::stod(c));
  }
  REQUIRE(f.size() > 1000);
  double mean = 0;
  for (double v : f) mean += v;
  mean /= static_cast<double>(f.size());
  CHECK(mean > 50e3);
  // peaks, not a constant: many local maxima well above the mean, and drops
  // to well below it after each break
  std::size_t peaks = 0;
  for (std::size_t i = 1; i + 1 < f.size(); ++i)
    if (f[i] > 1.5 * mean && f[i] >= f[i - 1] && f[i] > f[i + 1]) ++peaks;
  std::size_t low = 0;
  for (double v : f) low += v < 0.5 * mean;
  CHECK(peaks > 20);
  CHECK(low > f.size() / 20);
}

TEST_CASE("bad command lines exit non-zero with one clear line", "[cli][errors]") {
  const fs::path d = fresh_dir("bad");
  auto r = run("frobnicate");
  CHECK(r.code == 1);
  r = run("run " + kScenes + "/transit.toml --set ice.thicknes=0.8 --out " + d.string());
  CHECK(r.code == 1);
  CHECK(r.err.find("ice.thicknes") != std::string::npos);
  CHECK(r.err.find("ice.thickness") != std::string::npos);   // the suggestion
  r = run("run " + kScenes + "/transit.toml --set ice.thickness=-1 --out " + d.string());
  CHECK(r.code == 1);
  CHECK(r.err.find("ice.thickness") != std::string::npos);
  r = run("run " + kScenes + "/transit.toml --set ice.thickness=thick --out " + d.string());
  CHECK(r.code == 1);
  r = run("run /nonexistent/scene.toml --out " + d.string());
  CHECK(r.code == 1);
  CHECK(r.err.find("/nonexistent/scene.toml") != std::string::npos);
  // results already there: refused without --force
  REQUIRE(run("run " + kScenes + "/towed.toml --set run.duration=1 --set run.steady_from=0 --out " + d.string()).code == 0);
  r = run("run " + kScenes + "/towed.toml --set run.duration=1 --set run.steady_from=0 --out " + d.string());
  CHECK(r.code == 1);
  CHECK(r.err.find("--force") != std::string::npos);
  CHECK(run("run " + kScenes + "/towed.toml --set run.duration=1 --set run.steady_from=0 --force --out " + d.string()).code == 0);
}

TEST_CASE("levelice lindqvist prints the components and its inputs", "[cli][lindqvist]") {
  const fs::path out = fs::temp_directory_path() / "levelice_lq.json";
  const std::string cmd = kBin + " lindqvist --thickness 0.5 --speed 5 > " + out.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string j = slurp(out);
  // hand values of tests/ice_plugin/test_lindqvist.cpp for the same hull
  CHECK(j.find("\"crushing_N\": 49094.") != std::string::npos);
  CHECK(j.find("\"stem_angle_deg\"") != std::string::npos);
  CHECK(j.find("\"rho_i_kgpm3\"") != std::string::npos);
}
