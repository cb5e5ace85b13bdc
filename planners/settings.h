// Planner settings described once, for every front end: each setting's key (the Python keyword
// and the trajectory file's field), its command-line flag, its help, its range, and where it
// lives in PlannerOptions. A front end visits the descriptions: the CLI registers flags, the
// Python binding sets keywords, and each is checked against the same range.
#pragma once

#include <cstdint>
#include <string>

namespace urplan {

struct SettingInfo {
  const char* key;   // "goal_bias"; potential-field settings "zeta", ... (the planner's own)
  const char* flag;  // "--goal-bias", "--pf-zeta"
  const char* help;
  double min, max;         // the accepted range
  bool above_min = false;  // min itself excluded (a positive gain: min 0, above_min)
};

// Empty when `value` is in the setting's range, else what is wrong ("must be positive",
// "must be in [0, 1]", "must be a whole number" for a count).
std::string SettingValueError(const SettingInfo& info, double value, bool integer);

class SettingsVisitor {
 public:
  virtual ~SettingsVisitor() = default;
  virtual void Real(const SettingInfo& info, double& value) = 0;
  virtual void Integer(const SettingInfo& info, int& value) = 0;
  virtual void Integer64(const SettingInfo& info, std::int64_t& value) = 0;
};

}  // namespace urplan
