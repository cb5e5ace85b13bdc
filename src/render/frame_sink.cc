#include "src/render/frame_sink.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "src/core/types.h"
#include "src/platform/atomic_file.h"
#include "src/render/egl_context.h"

extern char** environ;

namespace urplan {
namespace {

constexpr std::size_t kQueueDepth = 3;  // frames waiting for the encoder

std::string FrameName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", index);
  return name;
}

}  // namespace

PngFolderSink::PngFolderSink(const std::string& folder) : folder_(folder) {
  std::error_code ec;
  created_folder_ = !std::filesystem::exists(folder_, ec);
  std::filesystem::create_directories(folder_, ec);
  if (ec || !std::filesystem::is_directory(folder_)) {
    throw InputError("cannot create the frame folder '" + folder_ + "': " + ec.message());
  }
  worker_ = std::thread([this] {
    const BlockInterrupts blocked;  // signals go to the rendering thread, which stops cleanly
    Work();
  });
}

PngFolderSink::~PngFolderSink() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    if (!finished_) queue_.clear();
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (finished_) return;
  // Unfinished (an error or a signal): no frames of a partial playback are left.
  for (int i = 0; i < written_; ++i) {
    std::remove((std::filesystem::path(folder_) / FrameName(i)).string().c_str());
  }
  std::error_code ec;
  if (created_folder_) std::filesystem::remove(folder_, ec);  // only when empty
}

void PngFolderSink::Write(const Image& frame) {
  ThrowIfInterrupted();
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < kQueueDepth || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.emplace_back(next_++, frame);
  changed_.notify_all();
}

void PngFolderSink::Work() {
  while (true) {
    std::pair<int, Image> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || done_; });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    try {
      WriteFrameAtomically((std::filesystem::path(folder_) / FrameName(job.first)).string(),
                           EncodePng(job.second));
      std::lock_guard<std::mutex> lock(mutex_);
      written_ = std::max(written_, job.first + 1);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
      changed_.notify_all();
      return;
    }
  }
}

void PngFolderSink::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (error_) std::rethrow_exception(error_);
  ThrowIfInterrupted();
  finished_ = true;
}

bool FfmpegAvailable() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    std::size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = dirs.substr(begin, end - begin);
    if (!dir.empty() && access((dir + "/ffmpeg").c_str(), X_OK) == 0) return true;
    begin = end + 1;
  }
  return false;
}

VideoSink::VideoSink(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (!FfmpegAvailable()) {
    throw RenderError(
        "ffmpeg is not installed, so no video can be written (sudo apt-get install ffmpeg); "
        "PNG frames can be written instead");
  }
  const std::filesystem::path target(path);
  temp_ = (target.parent_path() / ("." + target.filename().string() + ".partial.mp4")).string();
  registration_ = std::make_unique<TemporaryRegistration>(temp_);
  int fds[2];
  if (pipe(fds) != 0) throw RenderError(std::string("pipe: ") + std::strerror(errno));
  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {
      "ffmpeg",   "-nostdin", "-hide_banner", "-loglevel",  "error",   "-y",      "-f",
      "rawvideo", "-pix_fmt", "rgb24",        "-s",         size,      "-r",      rate,
      "-i",       "pipe:0",   "-an",          "-c:v",       "libx264", "-preset", "veryfast",
      "-pix_fmt", "yuv420p",  "-movflags",    "+faststart", "-f",      "mp4",     temp_};
  // H.264 in yuv420p needs even sizes: pad by one pixel where needed.
  if (width % 2 || height % 2) {
    args.insert(args.end() - 3, {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  const int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (rc != 0) {
    close(fds[1]);
    throw RenderError(std::string("cannot start ffmpeg: ") + std::strerror(rc));
  }
  pipe_ = fds[1];
}

VideoSink::~VideoSink() {
  // Unfinished: the encoder is stopped before it sees the end of its input (which would make it
  // finish the file), and the file is discarded.
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    while (waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  if (pipe_ >= 0) close(pipe_);
  if (!temp_.empty()) std::remove(temp_.c_str());  // unfinished: leave nothing behind
}

void VideoSink::Write(const Image& frame) {
  ThrowIfInterrupted();
  if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument("VideoSink: frames must all have the video's size");
  }
  std::size_t sent = 0;
  while (sent < frame.rgb.size()) {
    const ssize_t n = write(pipe_, frame.rgb.data() + sent, frame.rgb.size() - sent);
    if (n < 0 && errno == EINTR) {
      ThrowIfInterrupted();
      continue;
    }
    ThrowIfInterrupted();  // ffmpeg got the terminal's SIGINT too
    if (n < 0)
      throw RenderError(std::string("ffmpeg stopped reading frames: ") + std::strerror(errno));
    sent += static_cast<std::size_t>(n);
  }
}

void VideoSink::Finish() {
  close(pipe_);
  pipe_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  ThrowIfInterrupted();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw RenderError("ffmpeg failed writing '" + path_ + "' (exit status " +
                      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    throw InputError("cannot write '" + path_ + "': " + std::strerror(errno));
  }
  temp_.clear();
  registration_.reset();
}

}  // namespace urplan
