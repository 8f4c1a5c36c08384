#include "levelice/render/video.hpp"

#include <cerrno>
#include <csignal>
#include <pthread.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace levelice::render {

namespace fs = std::filesystem;

std::string find_on_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string p(path);
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (dir.empty()) dir.push_back('.');   // (not = ".": GCC 12 -Wrestrict false positive)
    const std::string full = dir + "/" + program;
    struct stat st{};
    if (stat(full.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(full.c_str(), X_OK) == 0) return full;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

void rgba_to_yuv420p(const Image& frame, std::vector<std::uint8_t>& out) {
  // BT.601, limited range (Y 16-235, U and V 16-240), as ffmpeg converts RGB
  // for yuv420p by default, in the usual 8-bit weights (Y = 16 + (66 R +
  // 129 G + 25 B) / 256, ...: 16-bit sums, which the compiler vectorises);
  // chroma from the mean of each 2x2 block.
  const std::size_t w = static_cast<std::size_t>(frame.width), h = static_cast<std::size_t>(frame.height);
  const std::size_t cw = w / 2, ch = h / 2;
  out.resize(w * h + 2 * cw * ch);
  std::uint8_t* const Y = out.data();
  std::uint8_t* const U = Y + w * h;
  std::uint8_t* const V = U + cw * ch;
  const std::uint8_t* const src = frame.rgba.data();
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* p = src + 4 * w * y;
    std::uint8_t* q = Y + w * y;
    for (std::size_t x = 0; x < w; ++x) {
      const std::uint16_t s = static_cast<std::uint16_t>(66 * p[4 * x] + 129 * p[4 * x + 1] + 25 * p[4 * x + 2] + 128);
      q[x] = static_cast<std::uint8_t>((s >> 8) + 16);
    }
  }
  for (std::size_t y = 0; y < ch; ++y) {
    const std::uint8_t* a = src + 4 * w * (2 * y);
    const std::uint8_t* b = a + 4 * w;
    std::uint8_t* u = U + cw * y;
    std::uint8_t* v = V + cw * y;
    for (std::size_t x = 0; x < cw; ++x) {
      const std::size_t i = 8 * x;
      const std::int16_t R = static_cast<std::int16_t>((a[i] + a[i + 4] + b[i] + b[i + 4] + 2) >> 2);
      const std::int16_t G = static_cast<std::int16_t>((a[i + 1] + a[i + 5] + b[i + 1] + b[i + 5] + 2) >> 2);
      const std::int16_t B = static_cast<std::int16_t>((a[i + 2] + a[i + 6] + b[i + 2] + b[i + 6] + 2) >> 2);
      u[x] = static_cast<std::uint8_t>(((-38 * R - 74 * G + 112 * B + 128) >> 8) + 128);
      v[x] = static_cast<std::uint8_t>(((112 * R - 94 * G - 18 * B + 128) >> 8) + 128);
    }
  }
}

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, int fps, int crf,
                           const std::string& preset)
    : path_(path), tmp_(path + ".partial"), log_(path + ".ffmpeg.log"), width_(width), height_(height) {
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) throw std::runtime_error("ffmpeg not found on PATH");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  const std::string q = std::to_string(crf);
  // even sizes: the frames go as yuv420p, converted here (a third of the
  // bytes through the pipe, and cheaper than ffmpeg's own conversion);
  // odd ones as RGBA, which ffmpeg refuses for yuv420p with its own message
  yuv_ = width % 2 == 0 && height % 2 == 0;
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-y", "-loglevel", "error",
                                   "-f", "rawvideo", "-pix_fmt", yuv_ ? "yuv420p" : "rgba", "-s", size, "-r", rate, "-i", "-",
                                   "-c:v", "libx264", "-preset", preset, "-crf", q, "-pix_fmt", "yuv420p",
                                   "-movflags", "+faststart", "-f", "mp4", tmp_};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);   // fewer wake-ups per 3.7 MB frame (best effort)
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ffmpeg.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(fds[0]);
  if (rc != 0) {
    close(fds[1]);
    throw std::runtime_error(ffmpeg + ": cannot start: " + std::strerror(rc));
  }
  pid_ = pid;
  fd_ = fds[1];
  writer_ = std::thread([this] { writer_loop(); });
}

VideoEncoder::~VideoEncoder() {
  if (!finished_) {
    close_pipe();
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
    }
    std::error_code ec;
    fs::remove(tmp_, ec);
    fs::remove(log_, ec);
  }
}

void VideoEncoder::writer_loop() {
  // a dead ffmpeg gives EPIPE here instead of killing the process
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &block, nullptr);
  for (;;) {
    std::vector<std::uint8_t> buf;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;
      buf = std::move(queue_.front());
      queue_.pop_front();
    }
    cv_.notify_all();
    std::size_t done = 0;
    while (done < buf.size() && !write_failed_) {
      const ssize_t n = ::write(fd_, buf.data() + done, buf.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        write_failed_ = true;
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    std::lock_guard<std::mutex> lock(mu_);
    spare_.push_back(std::move(buf));
  }
}

void VideoEncoder::write(const Image& frame) {
  if (frame.width != width_ || frame.height != height_) throw std::runtime_error("video: frame size changed");
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return queue_.size() < 3 || write_failed_; });
  if (write_failed_) throw std::runtime_error(path_ + ": ffmpeg stopped taking frames (see " + log_ + ")");
  std::vector<std::uint8_t> buf;
  if (!spare_.empty()) {
    buf = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  if (yuv_) rgba_to_yuv420p(frame, buf);
  else buf.assign(frame.rgba.begin(), frame.rgba.end());
  lock.lock();
  queue_.push_back(std::move(buf));
  ++frames_;
  lock.unlock();
  cv_.notify_all();
}

void VideoEncoder::close_pipe() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
  }
}

void VideoEncoder::finish() {
  close_pipe();
  int status = 0;
  if (pid_ > 0) {
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
    pid_ = -1;
  }
  finished_ = true;
  const bool ok = !write_failed_ && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::error_code ec;
  if (!ok) {
    fs::remove(tmp_, ec);
    throw std::runtime_error(path_ + ": ffmpeg failed (see " + log_ + ")");
  }
  fs::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot rename " + tmp_ + ": " + ec.message());
  // an empty log is noise
  if (fs::exists(log_) && fs::file_size(log_, ec) == 0) fs::remove(log_, ec);
}

PngSequence::PngSequence(std::string dir, std::string stem, int level)
    : dir_(std::move(dir)), stem_(std::move(stem)), level_(level) {}

std::string PngSequence::path_of(long index) const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-%05ld.png", index);
  return (fs::path(dir_) / (stem_ + buf)).string();
}

void PngSequence::write(const Image& frame) {
  write_png(path_of(frames_), frame, level_);
  ++frames_;
}

}  // namespace levelice::render
