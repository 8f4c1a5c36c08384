// Where frames go: an H.264 video through Debian's ffmpeg (raw frames, as
// yuv420p converted here or RGBA for odd sizes, piped into `ffmpeg -f
// rawvideo ... -c:v libx264 -pix_fmt yuv420p`, which browsers play), or
// numbered PNG files.
#pragma once

#include "levelice/render/image.hpp"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace levelice::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void write(const Image& frame) = 0;
  /// Completes the output (flushes, waits for the encoder, renames into
  /// place).  Without finish() the partial output is removed.
  virtual void finish() = 0;
  virtual long frames() const = 0;
};

/// `frame` as planar yuv420p (BT.601, limited range, the chroma of each 2x2
/// block its mean) into `out`; even width and height.
void rgba_to_yuv420p(const Image& frame, std::vector<std::uint8_t>& out);

/// Full path of `program` found on $PATH, or empty.
std::string find_on_path(const std::string& program);

/// Pipes frames into ffmpeg (run in its own process group, so that Ctrl-C
/// stops levelice, which then ends the video cleanly).  Writes to
/// `<path>.partial` and renames on finish().  A writer thread hands the
/// frames to ffmpeg while the next one is simulated and rendered.
class VideoEncoder : public FrameSink {
 public:
  /// Throws std::runtime_error if ffmpeg is not on $PATH or does not start.
  VideoEncoder(const std::string& path, int width, int height, int fps, int crf = 20,
               const std::string& preset = "veryfast");
  ~VideoEncoder() override;
  void write(const Image& frame) override;
  void finish() override;
  long frames() const override { return frames_; }

 private:
  void writer_loop();
  void close_pipe();
  std::string path_, tmp_, log_;
  int width_, height_;
  int fd_ = -1;
  int pid_ = -1;
  long frames_ = 0;
  bool finished_ = false;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::vector<std::uint8_t>> queue_;
  std::vector<std::vector<std::uint8_t>> spare_;
  bool yuv_ = false;   ///< frames piped as yuv420p (even sizes), else RGBA
  bool closing_ = false;
  bool write_failed_ = false;
  std::thread writer_;
};

/// `<dir>/<stem>-00000.png`, `-00001.png`, ... (frame i at T0 + i / fps).
class PngSequence : public FrameSink {
 public:
  PngSequence(std::string dir, std::string stem, int level = 3);
  void write(const Image& frame) override;
  void finish() override {}
  long frames() const override { return frames_; }
  std::string path_of(long index) const;

 private:
  std::string dir_, stem_;
  int level_;
  long frames_ = 0;
};

}  // namespace levelice::render
