// Shared pieces of the urplan command line: subcommand registration, scene options, JSON output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planners/planner.h"
#include "src/app/check.h"
#include "src/app/verify.h"
#include "src/certify/verifier.h"
#include "src/collision/collision_checker.h"
#include "src/io/trajectory_file.h"
#include "src/io/urscript.h"
#include "src/kinematics/kinematics.h"
#include "src/model/problem.h"
#include "src/model/scene.h"

namespace urplan::cli {

// A subcommand and what runs it; the function returns the exit status.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using Commands = std::vector<Command>;

void RegisterFk(CLI::App& root, Commands& commands);
void RegisterCheck(CLI::App& root, Commands& commands);
void RegisterIk(CLI::App& root, Commands& commands);
void RegisterBench(CLI::App& root, Commands& commands);
void RegisterPlan(CLI::App& root, Commands& commands);
void RegisterVerify(CLI::App& root, Commands& commands);
void RegisterExport(CLI::App& root, Commands& commands);
void RegisterSend(CLI::App& root, Commands& commands);
void RegisterStatus(CLI::App& root, Commands& commands);
void RegisterPlay(CLI::App& root, Commands& commands);
void RegisterScene(CLI::App& root, Commands& commands);
void RegisterTask(CLI::App& root, Commands& commands);
// `urplan cache path` and `urplan cache clear` (src/model/model_cache.h).
void RegisterCache(CLI::App& root, Commands& commands);
// `urplan model decompose` (src/edit/decompose_model.h).
void RegisterModel(CLI::App& root, Commands& commands);
// Tasks through `urplan export` and `urplan verify`: whether a file is a task result or a task
// program, and the task commands' work for it.
bool IsTaskInput(const std::string& path);
int ExportTaskFor(const std::string& input, const std::string& scene, const std::string& out,
                  const std::string& name, double start_tolerance);
int VerifyTaskFor(const std::string& input, const std::string& scene);
int PlayTaskFor(const std::string& input, const std::string& scene, const std::string& video,
                const std::string& frames, int width, int height, double fps,
                const std::string& quality);
// Adds `bench plan` under the bench command.
void RegisterBenchPlan(CLI::App& bench, Commands& commands);
void RegisterBenchVerify(CLI::App& bench, Commands& commands);
void RegisterBenchIk(CLI::App& bench, Commands& commands);
void RegisterBenchPlay(CLI::App& bench, Commands& commands);
void RegisterBenchGenerate(CLI::App& bench, Commands& commands);
void RegisterBenchSuite(CLI::App& bench, Commands& commands);

// Exit statuses (docs/DESIGN.md): done/yes, a negative answer, bad input, internal error.
// The longest --time-limit and --cpu-time-limit of every command (seconds: a day).
inline constexpr double kMaxTimeLimit = 86400.0;

inline constexpr int kExitOk = 0;
inline constexpr int kExitNo = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternal = 3;
// urplan send --follow: a stop was needed and RTDE did not confirm it (the arm may still move).
inline constexpr int kExitStopUnconfirmed = 4;

// --joints, --tcp and --exclude, which every command that loads a scene accepts.
struct SceneFlags {
  std::vector<std::string> joints;
  std::string tcp = "tcp";
  CLI::Option* tcp_option = nullptr;
  std::vector<std::string> exclude;  // BODY:BODY each
  void Add(CLI::App* app);
  // What the user gave: joints when given, the TCP when given.
  SceneOverrides overrides() const;
  // The overrides over the defaults (a scene given directly); with a problem (verify and export
  // --problem), its exclusions are added too.
  SceneOptions options(const std::optional<Problem>& problem = std::nullopt) const;
};

// The scene, a configuration (or a problem's start and goal) as the user gave them.
struct ConfigurationInput {
  std::string scene;
  std::string q;
  std::string problem;
  bool degrees = false;
  SceneFlags scene_flags;
  // Adds --scene, --q, --deg, --problem, --joints, --tcp.
  void Add(CLI::App* app);
  struct Loaded {
    std::shared_ptr<const Scene> scene;
    // The named configurations: ("q") or ("start", "goal"), in radians.
    std::vector<std::pair<std::string, JointVector>> configurations;
    std::string source;    // "--q" or the problem file, for messages
    bool degrees = false;  // whether the user gave degrees, for messages
  };
  // Loads the scene and the configurations; limits are the caller's to check.
  Loaded Load() const;
};

// {"site", "pos" [m], "quat" [w,x,y,z] (world), "pose": [x,y,z,rx,ry,rz] (the arm's base frame,
// metres and a rotation vector, as the pendant)}.
nlohmann::ordered_json PoseJson(const Scene& scene, const std::string& site, const Pose& pose);

// --clearance, --a, --v, --t, --r (with `r_help`), --max-speed, --max-accel: how a motion is
// verified (urplan verify and urplan export).
void AddVerifyOptions(CLI::App* app, VerifyOptions& v, const std::string& r_help);

// A flag for every planner setting the registry describes (planners/registry.h), with its
// range checked. Flags name settings, not fields: several planners share --step, and each has its
// own default. ApplyTo sets the given ones on the planner chosen, through the registry, and
// refuses a flag the planner does not take.
class PlannerSettingFlags {
 public:
  void Add(CLI::App* app);
  void ApplyTo(const std::string& planner, PlannerOptions& options) const;

 private:
  struct Flag {
    std::string key, flag;
    double value = 0;
    CLI::Option* option = nullptr;
  };
  std::vector<std::unique_ptr<Flag>> flags_;
};
// "rrt (the report's RRT ...), rrt-connect (...), ...": the registry's names and summaries.
std::string PlannerHelp();

// Prints a JSON document on stdout.
void PrintJson(const nlohmann::ordered_json& doc);

}  // namespace urplan::cli
