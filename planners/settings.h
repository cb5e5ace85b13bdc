// Each planner's own settings, one struct per planner (as VAMP's rrtc_settings), and their
// descriptions, written once for every front end: each setting's key (the Python keyword and the
// trajectory file's field), its command-line flag, its help, its range, and where it lives. A
// front end visits the descriptions: the CLI registers flags, the Python binding sets keywords,
// and each is checked against the same range. The settings every planner shares (seed, limits,
// padding, post-processing) are PlannerOptions' (planners/planner.h).
#pragma once

#include <cstdint>
#include <string>

namespace urplan {

// The report's RRT (planners/rrt.h).
struct RrtSettings {
  double step = 0.05;            // radians: the extension step
  double goal_tolerance = 0.05;  // radians (joint-space distance) at which it connects to the goal
  double goal_bias = 0.3;        // probability that the sample is the goal
  int max_extend_steps = 10;     // steps per extension
};

// RRT-Connect (planners/rrt_connect.h).
struct RrtConnectSettings {
  double step = 0.3;  // radians: the extension step
};

// The potential field (planners/potential_field.h).
struct PotentialFieldSettings {
  double zeta = 1.0;            // attractive gain
  double eta = 1e-5;            // repulsive gain
  double rho0 = 0.10;           // influence distance of obstacles [m]
  double d_star = 0.20;         // attraction: parabolic within, conic beyond [m]
  double step = 0.03;           // largest joint-space step [rad]
  int window = 40;              // steps without a drop in potential that mean a local minimum
  int walk_length = 25;         // random steps of an escape (longer when one does not help)
  double arrival = 0.03;        // workspace error [m] below which attraction moves to joint space
  double connect_radius = 1.0;  // joint-space distance [rad] from which the goal is tried directly
  double joint_weight = 0.05;   // share of joint-space attraction before arrival
};

// OMPL's planners (planners/ompl_planner.h): RRTConnect's range, RRT's goal bias.
struct OmplSettings {
  double step = 0.3;
  double goal_bias = 0.3;
};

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
