#include "src/verifier.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "src/certifier.h"
#include "src/collision_checker.h"

namespace urplan {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

VerifyReport Verify(const std::shared_ptr<const Scene>& scene, const Path& path,
                    const VerifyOptions& options) {
  VerifyReport report;
  auto add = [&](std::string kind, std::string message, int segment = -1) {
    report.violations.push_back({std::move(kind), std::move(message), segment});
  };
  if (path.empty()) {
    add("empty", "the trajectory has no waypoints");
    return report;
  }
  report.segments = static_cast<int>(path.size()) - 1;
  if (options.start && (path.front() - *options.start).cwiseAbs().maxCoeff() > 1e-9) {
    add("start", "the first waypoint is not the problem's start");
  }
  if (options.goal && (path.back() - *options.goal).cwiseAbs().maxCoeff() > 1e-9) {
    add("goal", "the last waypoint is not the problem's goal");
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    for (const auto& v : scene->LimitViolations(path[i])) {
      add("limits", "waypoint " + std::to_string(i) + ": " + scene->DescribeViolation(v, true));
    }
  }

  CollisionChecker checker(scene);
  Certifier certifier(checker, options.clearance);
  report.min_clearance = std::numeric_limits<double>::infinity();
  bool limits_ok = true;  // a segment with an end outside the limits is not walked
  for (const Violation& v : report.violations) limits_ok = limits_ok && v.kind != "limits";
  // A single waypoint is a segment of no length: its configuration is still checked.
  const int walks = std::max(report.segments, 1);
  for (int s = 0; s < walks && limits_ok; ++s) {
    const SegmentCertificate c =
        certifier.Certify(path[s], path[std::min<std::size_t>(s + 1, path.size() - 1)]);
    if (c.min_clearance < report.min_clearance) {
      report.min_clearance = c.min_clearance;
      report.min_clearance_segment = s;
      report.min_clearance_s = c.min_clearance_s;
      report.geom1 = c.geom1;
      report.geom2 = c.geom2;
    }
    if (!c.certified) {
      const std::string where =
          "segment " + std::to_string(s) + Format(" at s = %.6f: ", c.s) +
          (c.geom1 >= 0 ? scene->GeomName(c.geom1) + " vs " + scene->GeomName(c.geom2)
                        : std::string("?"));
      if (c.min_clearance < 0) {
        add("collision", where + Format(" in contact (%.3f mm deep)", -c.min_clearance * 1e3), s);
      } else {
        add("clearance",
            where + Format(" %.3f mm apart, %.3f mm required", c.min_clearance * 1e3,
                           options.clearance * 1e3),
            s);
      }
    }
  }
  report.checks = checker.checks();

  const Timing timing = TimePath(path, options.move);
  report.duration = timing.duration;
  for (int i = 0; i < kArmJoints; ++i) {
    if (timing.peak_speed[i] > options.max_speed * (1 + 1e-12)) {
      add("speed",
          scene->joint_names()[i] + Format(" reaches %.4g rad/s, above the limit %.4g rad/s",
                                           timing.peak_speed[i], options.max_speed));
    }
    if (timing.peak_accel[i] > options.max_accel * (1 + 1e-12)) {
      add("acceleration",
          scene->joint_names()[i] + Format(" reaches %.4g rad/s^2, above the limit %.4g rad/s^2",
                                           timing.peak_accel[i], options.max_accel));
    }
  }
  report.verified = report.violations.empty();
  return report;
}

}  // namespace urplan
