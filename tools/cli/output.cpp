#include "output.hpp"

#include "levelice/error.hpp"

#include <cmath>
#include <csignal>

namespace levelice::cli {

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".partial") {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw IoError("cannot write " + tmp_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.close();
  if (!out_) throw IoError("writing " + tmp_.string() + " failed");
  fs::rename(tmp_, path_);
  committed_ = true;
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

void prepare_output_dir(const fs::path& dir, const std::vector<std::string>& results, bool force,
                        const std::string& option) {
  std::string present;
  for (const auto& r : results)
    if (fs::exists(dir / r)) present += (present.empty() ? "" : ", ") + r;
  if (!present.empty()) {
    if (!force)
      throw InputError(option, dir.string(),
                       "already holds results (" + present + "); use --force to replace them");
    for (const auto& r : results) fs::remove(dir / r);
  }
  fs::create_directories(dir);
}

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }
}  // namespace

bool stop_requested() { return g_stop_signal != 0; }
int stop_signal() { return static_cast<int>(g_stop_signal); }
void request_stop_for_testing() { g_stop_signal = SIGINT; }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace levelice::cli
