// The fuzz targets' bodies, shared by the libFuzzer programs (tests/fuzz/fuzz_*.cc, built with
// -DURPLAN_FUZZ=ON and clang) and by the test that replays the inputs the fuzzers found
// (tests/fuzz_regression_test.cc). Bad input must end in InputError and nothing else (no crash,
// no sanitizer report, no other exception); a broken promise traps.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "src/core/types.h"
#include "src/edit/obstacle_io.h"
#include "src/edit/scene_edit.h"
#include "src/io/rtde.h"
#include "src/io/script_stamp.h"
#include "src/io/secondary.h"
#include "src/io/trajectory_file.h"
#include "src/io/urscript.h"
#include "src/model/problem.h"
#include "src/model/scene.h"

namespace urplan::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Problem JSON (ParseProblem).
inline int FuzzProblem(const std::uint8_t* data, std::size_t size) {
  try {
    ParseProblem(Text(data, size), "fuzz/problem.json");
  } catch (const InputError&) {
  }
  return 0;
}

// Trajectory JSON (ParseTrajectory) for the seed scene.
inline int FuzzTrajectory(const std::uint8_t* data, std::size_t size) {
  static const auto scene =
      Scene::Load(std::string(URPLAN_SOURCE_DIR) + "/mjcf/scenes/seed_workspace.xml");
  try {
    const Path path = ParseTrajectoryFile(Text(data, size), "fuzz/trajectory.json", *scene).path;
    if (path.empty()) __builtin_trap();  // the reader promises at least one point
  } catch (const InputError&) {
  }
  return 0;
}

// The URScript reader, the motion of what it reads and the stamp check; then the writer: a
// program that reads must write out text that reads back as the same motion.
inline int FuzzUrScript(const std::uint8_t* data, std::size_t size) {
  const std::string text = Text(data, size);
  CheckStamp(text);
  try {
    const UrProgram program = ParseUrScript(text, "fuzz.script");
    const ScriptMotion motion = MotionOf(program, "fuzz.script");
    if (program.name.empty()) return 0;  // a bare program: the writer makes def programs
    const UrProgram again = ParseUrScript(WriteUrScript(program), "rewritten.script");
    const ScriptMotion motion_again = MotionOf(again, "rewritten.script");
    if (motion_again.path != motion.path || motion_again.blend != motion.blend) __builtin_trap();
    if (motion_again.guard.has_value() != motion.guard.has_value()) __builtin_trap();
    if (motion.guard && (motion_again.guard->start != motion.guard->start ||
                         motion_again.guard->tolerance != motion.guard->tolerance)) {
      __builtin_trap();
    }
  } catch (const InputError&) {
  }
  return 0;
}

// The RTDE client's session (rtde::ReadArmState) against a controller whose replies are the
// input: the first byte sets how many bytes each read returns (1 to 256), so packages split
// anywhere; the rest is what the controller sends. The end of the input is the peer closing.
// Anything that is not the session must be an RtdeError; a state that reads must be finite.
class MemoryStream : public rtde::Stream {
 public:
  MemoryStream(std::string bytes, std::size_t chunk) : bytes_(std::move(bytes)), chunk_(chunk) {}
  void Write(std::string_view bytes) override { written_ += bytes.size(); }
  bool Read(std::string* out) override {
    if (pos_ >= bytes_.size()) return false;
    const std::size_t n = std::min(chunk_, bytes_.size() - pos_);
    out->append(bytes_, pos_, n);
    pos_ += n;
    return true;
  }

 private:
  std::string bytes_;
  std::size_t chunk_, pos_ = 0, written_ = 0;
};

inline int FuzzRtde(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  MemoryStream stream(Text(data + 1, size - 1), std::size_t{data[0]} + 1);
  try {
    const rtde::ArmState state = rtde::ReadArmState(stream);
    if (!state.actual_q.allFinite()) __builtin_trap();
    for (const double x : state.actual_tcp_pose) {
      if (!std::isfinite(x)) __builtin_trap();
    }
  } catch (const rtde::RtdeError&) {
  }
  return 0;
}

// The secondary interface's package reader and robot-message parser, over a stream cut anywhere:
// every package it takes is one the stream held, and every message describes itself.
inline int FuzzSecondary(const std::uint8_t* data, std::size_t size) {
  std::string buffer = Text(data, size);
  try {
    while (std::optional<secondary::Package> p = secondary::TakePackage(&buffer)) {
      if (std::optional<secondary::RobotMessage> m = secondary::ParseRobotMessage(*p)) {
        const std::string line = m->Describe();
        if (line.empty()) __builtin_trap();
        for (const char c : m->text) {
          if (c < 0x20 || c >= 0x7f) __builtin_trap();  // only printable text reaches a user
        }
      }
    }
  } catch (const secondary::SecondaryError&) {
  }
  return 0;
}

// Obstacle lists (CSV and JSON, as `urplan scene import` reads them); the CSV urplan writes of
// what it read must read back as the same capsules.
inline int FuzzObstacles(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the file name: .csv, .json, or no extension (the format is sniffed).
  static const char* const kNames[] = {"fuzz.csv", "fuzz.json", "fuzz.txt"};
  try {
    const auto obstacles = ParseObstacles(Text(data + 1, size - 1), kNames[data[0] % 3]);
    const auto again = ParseObstacles(ObstaclesCsv(obstacles), "again.csv");
    if (again.size() != obstacles.size()) __builtin_trap();
    for (std::size_t i = 0; i < again.size(); ++i) {
      const double scale = 1 + obstacles[i].from.norm() + obstacles[i].to.norm();
      if ((again[i].from - obstacles[i].from).norm() > 1e-9 * scale ||
          (again[i].to - obstacles[i].to).norm() > 1e-9 * scale ||
          again[i].radius != obstacles[i].radius) {
        __builtin_trap();
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}

// A copy of the project's models in a fresh folder, so that fuzzed scenes' includes resolve.
inline std::filesystem::path SceneWorkspace() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("urplan_fuzz_scene_" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    fs::copy(fs::path(URPLAN_SOURCE_DIR) / "mjcf", d / "mjcf", fs::copy_options::recursive);
    return d;
  }();
  return dir;
}

// The scene editor on fuzzed MJCF text: read as `urplan scene list` reads it, then given a
// capsule as `urplan scene add-capsule` does, which MuJoCo compiles.
inline int FuzzSceneEditor(const std::uint8_t* data, std::size_t size) {
  const auto scenes = SceneWorkspace() / "mjcf" / "scenes";
  const auto path = scenes / "fuzz.xml";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    SceneFile file(path.string());
    for (const Obstacle& c : file.obstacles()) {
      // Listed obstacles are real solids: positive sizes.
      const bool real = c.type == ObstacleType::kBox ? (c.size.array() > 0).all() : c.radius > 0;
      if (!real) __builtin_trap();
    }
    Capsule c;
    c.from = {0.6, 0.6, 0.1};
    c.to = {0.6, 0.6, 0.4};
    c.radius = 0.05;
    file.AddCapsule(c);
    file.Result((scenes / "out.xml").string());
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace urplan::fuzz
