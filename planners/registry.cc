#include "planners/registry.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "planners/ompl_planner.h"
#include "planners/potential_field.h"
#include "planners/rrt.h"
#include "planners/rrt_connect.h"
#include "src/core/names.h"

namespace urplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<PlannerEntry> MakeRegistry() {
  std::vector<PlannerEntry> out = {
      // name, summary, in the default set, factory, own settings
      {"rrt", "the report's RRT (30 % goal bias, fixed steps, at most 10 a sample)", true,
       [](const PlannerOptions& o) { return std::make_unique<Rrt>(o.rrt); },
       [](PlannerOptions& o, SettingsVisitor& v) { DescribeRrtSettings(o.rrt, v); }},
      {"rrt-connect", "RRT-Connect with lazy edge checks", true,
       [](const PlannerOptions& o) { return std::make_unique<RrtConnect>(o.rrt_connect); },
       [](PlannerOptions& o, SettingsVisitor& v) { DescribeRrtConnectSettings(o.rrt_connect, v); }},
      {"pf", "potential field (J^T forces from mj_jac, random walks out of local minima)", true,
       [](const PlannerOptions& o) { return std::make_unique<PotentialField>(o.pf); },
       [](PlannerOptions& o, SettingsVisitor& v) { DescribePotentialFieldSettings(o.pf, v); }},
  };
  for (PlannerEntry& e : OmplPlannerEntries()) out.push_back(std::move(e));
  return out;
}

// Collects the settings' descriptions (and their current values' addresses).
class Collect : public SettingsVisitor {
 public:
  struct Item {
    SettingInfo info;
    double* real = nullptr;
    int* integer = nullptr;
    std::int64_t* integer64 = nullptr;
  };
  std::vector<Item> items;
  void Real(const SettingInfo& info, double& value) override { items.push_back({info, &value}); }
  void Integer(const SettingInfo& info, int& value) override {
    items.push_back({info, nullptr, &value});
  }
  void Integer64(const SettingInfo& info, std::int64_t& value) override {
    items.push_back({info, nullptr, nullptr, &value});
  }
};

}  // namespace

const std::vector<PlannerEntry>& Planners() {
  static const std::vector<PlannerEntry> registry = MakeRegistry();
  return registry;
}

const PlannerEntry* FindPlanner(const std::string& name) {
  for (const PlannerEntry& e : Planners()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> PlannerNames() {
  std::vector<std::string> names;
  for (const PlannerEntry& e : Planners()) names.push_back(e.name);
  return names;
}

std::vector<std::string> DefaultPlannerNames() {
  std::vector<std::string> names;
  for (const PlannerEntry& e : Planners()) {
    if (e.in_default_set) names.push_back(e.name);
  }
  return names;
}

std::unique_ptr<SearchAlgorithm> MakeSearchAlgorithm(const std::string& name,
                                                     const PlannerOptions& options) {
  if (const PlannerEntry* e = FindPlanner(name)) return e->make(options);
  if (name.rfind("ompl:", 0) == 0 && !HaveOmpl()) {
    throw InputError("planner '" + name +
                     "': this urplan was built without OMPL (install "
                     "libompl-dev and rebuild); planners are: " +
                     JoinNames(PlannerNames()));
  }
  throw InputError("unknown planner '" + name + "'" + DidYouMean(name, PlannerNames()) +
                   "; planners are: " + JoinNames(PlannerNames()));
}

void DescribeSharedSettings(PlannerOptions& o, SettingsVisitor& v) {
  v.Integer64({"max_iterations", "--max-iterations", "Iterations of the search", 1, 1e15},
              o.max_iterations);
  v.Real({"padding", "--padding", "Clearance [m] planned around every geom", 0.0, 1.0}, o.padding);
  v.Real({"resolution", nullptr,
          "Edge resolution [rad]: of the fastest-moving joint between checks", 1e-6, kPi / 2},
         o.resolution);
  v.Integer(
      {"shortcut_attempts", "--shortcut-attempts", "Post-processing shortcut attempts", 0, 1e9},
      o.shortcut_attempts);
}

void DescribeStepSetting(double& step, SettingsVisitor& v) {
  v.Real({"step", "--step",
          "Extension step [rad] (default: rrt 0.05, rrt-connect and ompl:RRTConnect 0.3)", 0.0,
          10.0, true},
         step);
}

void DescribeGoalBiasSetting(double& goal_bias, SettingsVisitor& v) {
  v.Real({"goal_bias", "--goal-bias", "RRT: probability that a sample is the goal (default 0.3)",
          0.0, 1.0},
         goal_bias);
}

void DescribePlannerSettings(const std::string& planner, PlannerOptions& options,
                             SettingsVisitor& visitor) {
  const PlannerEntry* e = FindPlanner(planner);
  if (!e) MakeSearchAlgorithm(planner);  // throws the message naming the known planners
  DescribeSharedSettings(options, visitor);
  if (e->describe) e->describe(options, visitor);
}

void DescribeAllSettings(PlannerOptions& options, SettingsVisitor& visitor) {
  // Each flag once: planners that share a setting (--step) describe the same field.
  class Once : public SettingsVisitor {
   public:
    explicit Once(SettingsVisitor& inner) : inner_(inner) {}
    void Real(const SettingInfo& i, double& v) override {
      if (First(i)) inner_.Real(i, v);
    }
    void Integer(const SettingInfo& i, int& v) override {
      if (First(i)) inner_.Integer(i, v);
    }
    void Integer64(const SettingInfo& i, std::int64_t& v) override {
      if (First(i)) inner_.Integer64(i, v);
    }

   private:
    bool First(const SettingInfo& i) { return seen_.insert(i.flag ? i.flag : i.key).second; }
    SettingsVisitor& inner_;
    std::set<std::string> seen_;
  } once(visitor);
  DescribeSharedSettings(options, once);
  for (const PlannerEntry& e : Planners()) {
    if (e.describe) e.describe(options, once);
  }
}

std::string SettingValueError(const SettingInfo& i, double value, bool integer) {
  char range[96];
  std::snprintf(range, sizeof range, "%s%g, %g]", i.above_min ? "(" : "[", i.min, i.max);
  if (!std::isfinite(value) || value < i.min || value > i.max || (i.above_min && value == i.min)) {
    if (i.above_min && i.min == 0 && i.max == kInf) return "must be positive";
    return std::string("must be in ") + range;
  }
  if (integer && value != std::floor(value)) return "must be a whole number";
  return "";
}

void SetPlannerSetting(const std::string& planner, PlannerOptions& options, const std::string& key,
                       double value) {
  Collect collect;
  DescribePlannerSettings(planner, options, collect);
  std::vector<std::string> keys;
  for (const Collect::Item& item : collect.items) {
    keys.push_back(item.info.key);
    if (key != item.info.key) continue;
    const std::string error = SettingValueError(item.info, value, !item.real);
    if (!error.empty()) throw InputError("planner setting '" + key + "' " + error);
    if (item.real) {
      *item.real = value;
      return;
    }
    if (item.integer) *item.integer = static_cast<int>(value);
    if (item.integer64) *item.integer64 = static_cast<std::int64_t>(value);
    return;
  }
  throw InputError("planner '" + planner + "' has no setting '" + key +
                   "'; its settings are: " + JoinNames(keys));
}

}  // namespace urplan
