// Helpers shared by the tests: where the project's files are, temporary files, running the CLI.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/types.h>

#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "src/model/scene.h"

namespace urplan::testing {

// tests/data/urdf_arm/arm6.urdf's base and shoulder overlap at the first joint in every pose and
// MuJoCo collides them (the base is welded to the world); URDF cannot say <contact><exclude>, so
// every use names the exclusion: --exclude for the CLI, SceneOptions here.
inline constexpr char kUrdfArmExclude[] = "base_link:shoulder_link";
inline SceneOptions UrdfArmOptions(const std::string& tcp = "tcp") {
  SceneOptions options;
  options.tcp = tcp;
  options.exclude = {{"base_link", "shoulder_link"}};
  return options;
}

// A planner's wall-time limit in a test whose verdict must not depend on the clock: a safety net
// far above the quiet time (the budget that decides is the planner's iterations, which are
// deterministic), so that a slow or busy machine gives the same verdict.
inline constexpr double kSafetyNetSeconds = 900.0;

// Wall-time limits in tests are multiplied by this: sanitizer builds run several times slower.
#ifdef URPLAN_SANITIZED
inline constexpr double kTimeScale = 6.0;
#else
inline constexpr double kTimeScale = 1.0;
#endif

// A path inside the source tree.
std::string SourcePath(const std::string& relative);

// The text of a file inside the source tree.
std::string ReadSource(const std::string& relative);

// The bytes of any file (empty when it cannot be read).
std::string ReadFile(const std::string& path);

// How many cases a randomised test runs: the environment variable `env` when set (to run more, e.g.
// for a closing note), else `plain`, or `sanitized` in sanitizer builds (several times slower).
int CaseCount(const char* env, int plain, int sanitized);

// A path inside ../shared/models; empty when the folder is absent (a user's clone has none).
std::string SharedModel(const std::string& relative);

// A fresh temporary folder, removed when the object goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to `name` inside the folder and returns its path.
  std::string Write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs the urplan binary with these arguments (no shell expansion).
CliResult RunCli(const std::vector<std::string>& args);

// The same in the background: start, signal, wait.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args);
  ~CliProcess();  // kills a process not waited for
  void Signal(int signal);
  CliResult Wait();
  std::string Stderr() const;  // so far
  // Whether the process has ended (it is not reaped: Wait still gives its status).
  bool Exited() const;

 private:
  TempDir dir_;
  pid_t pid_ = -1;
};

// A TCP listener on 127.0.0.1 at a free port, standing in for a controller's interface.
class LoopbackListener {
 public:
  LoopbackListener();
  ~LoopbackListener();
  LoopbackListener(const LoopbackListener&) = delete;
  LoopbackListener& operator=(const LoopbackListener&) = delete;
  int port() const { return port_; }
  int fd() const { return fd_; }
  // Accepts one connection (waiting at most `wait_ms`) and returns every byte received until the
  // peer closes; nullopt when nobody connected in time.
  std::future<std::optional<std::string>> Receive(int wait_ms = 20000);
  // Whether a connection is waiting to be accepted now.
  bool Pending() const;

 private:
  int fd_ = -1;
  int port_ = 0;
};

// Accepts one connection on a listening socket within `wait_ms`; -1 when none came.
int AcceptWithin(int listen_fd, int wait_ms);

}  // namespace urplan::testing

// Skips the test, saying why, when a model from ../shared is absent.
#define URPLAN_REQUIRE_SHARED(path)                                                  \
  if ((path).empty()) {                                                              \
    GTEST_SKIP() << "../shared/models is absent (a user's clone has none): skipped"; \
  }
