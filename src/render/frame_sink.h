// Where rendered frames go: numbered PNG files in a folder (encoded on a worker thread, so that
// rendering and compression overlap), or an MP4/H.264 video through ffmpeg (raw rgb24 frames on
// its stdin, yuv420p so that common players show it). Files appear whole or not at all.
#pragma once

#include <sys/types.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "src/platform/interrupt.h"
#include "src/render/png_io.h"

namespace urplan {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void Write(const Image& frame) = 0;
  // Completes the output (waits for pending frames, closes the video); throws on failure.
  virtual void Finish() = 0;
};

class PngFolderSink : public FrameSink {
 public:
  // Frames go to folder/frame_00000.png, ...; the folder is created when missing. Unless
  // Finish succeeds, the destructor removes the frames written (and the folder if it made it).
  explicit PngFolderSink(const std::string& folder);
  ~PngFolderSink() override;
  void Write(const Image& frame) override;
  void Finish() override;
  int written() const { return next_; }

 private:
  void Work();

  std::string folder_;
  bool created_folder_ = false, finished_ = false;
  int next_ = 0, written_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<int, Image>> queue_;
  bool done_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

// Whether an `ffmpeg` program is on PATH.
bool FfmpegAvailable();

class VideoSink : public FrameSink {
 public:
  // Starts ffmpeg writing `path` (MP4, H.264, yuv420p) from width x height rgb24 frames; throws
  // RenderError when ffmpeg is not installed. The file appears only when Finish succeeds.
  VideoSink(const std::string& path, int width, int height, double fps);
  ~VideoSink() override;
  void Write(const Image& frame) override;
  void Finish() override;

 private:
  std::string path_, temp_;
  std::unique_ptr<TemporaryRegistration> registration_;  // the handler deletes temp_
  int width_, height_;
  pid_t pid_ = -1;
  int pipe_ = -1;
};

}  // namespace urplan
