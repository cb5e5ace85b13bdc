#include "planners/ompl_planner.h"

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <mutex>

#include "src/core/types.h"

namespace urplan {
namespace {

std::atomic<OmplFactory> factory{nullptr};

// Where the module may be: $URPLAN_OMPL_MODULE alone when it is set; otherwise beside the running
// program (the build folder), then the installed library folder relative to it and as configured.
std::vector<std::string> ModuleCandidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("URPLAN_OMPL_MODULE"); env && *env) return {env};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path dir = exe.parent_path();
    out.push_back((dir / URPLAN_OMPL_MODULE_NAME).string());
    out.push_back((dir / ".." / URPLAN_OMPL_MODULE_RELATIVE / URPLAN_OMPL_MODULE_NAME).string());
  }
  out.push_back(std::string(URPLAN_OMPL_MODULE_INSTALLED));
  return out;
}

// Loads the module once (its objects register the factory); the reason when it cannot.
std::string LoadModule() {
  static std::mutex mutex;
  static std::string failure;
  static bool tried = false;
  std::lock_guard<std::mutex> lock(mutex);
  if (factory.load() || tried) return factory.load() ? std::string() : failure;
  tried = true;
  std::string errors;
  for (const std::string& path : ModuleCandidates()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      errors += "; " + path + ": no such file";
      continue;
    }
    // Kept loaded for the rest of the process: the planners' code lives in it.
    if (dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL) && factory.load()) return {};
    const char* why = dlerror();
    errors += "; " + path + ": " + (why ? why : "loaded, but it registered no planners");
  }
  failure = "the OMPL module " + std::string(URPLAN_OMPL_MODULE_NAME) +
            " cannot be loaded (this build has OMPL's planners there; set URPLAN_OMPL_MODULE to "
            "its path)" +
            (errors.empty() ? std::string(": nowhere to look") : ": " + errors.substr(2));
  return failure;
}

}  // namespace

void SetOmplFactory(OmplFactory make) { factory.store(make); }

std::unique_ptr<SearchAlgorithm> MakeOmplSearch(const std::string& name,
                                                const OmplSettings& settings) {
  if (const std::string why = LoadModule(); !why.empty()) throw InputError(name + ": " + why);
  return factory.load()(name, settings);
}

bool HaveOmpl() { return true; }

std::vector<std::string> OmplPlannerNames() {
  return {"ompl:RRTConnect", "ompl:RRT", "ompl:RRTstar", "ompl:BITstar"};
}

std::vector<PlannerEntry> OmplPlannerEntries() {
  auto make = [](const std::string& name) {
    return [name](const PlannerOptions& o) { return MakeOmplSearch(name, o.ompl); };
  };
  return {
      {"ompl:RRTConnect", "OMPL's RRTConnect", false, make("ompl:RRTConnect"),
       [](PlannerOptions& o, SettingsVisitor& v) { DescribeStepSetting(o.ompl.step, v); }},
      {"ompl:RRT", "OMPL's RRT", false, make("ompl:RRT"),
       [](PlannerOptions& o, SettingsVisitor& v) { DescribeGoalBiasSetting(o.ompl.goal_bias, v); }},
      {"ompl:RRTstar", "OMPL's RRT* (asymptotically optimal)", false, make("ompl:RRTstar"), {}},
      {"ompl:BITstar", "OMPL's BIT* (asymptotically optimal)", false, make("ompl:BITstar"), {}},
  };
}

}  // namespace urplan
