#include "src/certify/verifier.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "src/certify/blend.h"
#include "src/certify/certifier.h"
#include "src/collision/collision_checker.h"
#include "src/kinematics/kinematics.h"

namespace urplan {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

void CertifyBlends(const std::shared_ptr<const Scene>& scene, const ProgramMotion& motion,
                   const VerifyOptions& options, CollisionChecker& checker, VerifyReport* report) {
  const Path& path = motion.path;
  auto radius = [&](std::size_t i) { return motion.blend[i]; };
  auto add = [&](std::string kind, std::string message, int segment) {
    report->violations.push_back({std::move(kind), std::move(message), segment});
  };
  std::unique_ptr<Kinematics> kinematics;
  std::unique_ptr<BlendCertifier> certifier;
  // The previous blended corner: its index and how far its region reaches onto the next segment.
  int previous_corner = -1;
  double previous_exit = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double r = radius(i);
    if (!(r > 0)) continue;
    const std::string at = "waypoint " + std::to_string(i) + Format(" (r = %.4g m): ", r);
    if (i == 0 || i + 1 == path.size()) {
      add("blend", at + "a blend at the first or last waypoint cannot be certified; use r = 0",
          static_cast<int>(i));
      continue;
    }
    if (!scene->has_tcp()) {
      add("blend", at + "blends need a TCP to know where the blend starts", static_cast<int>(i));
      continue;
    }
    if (!certifier) {
      kinematics = std::make_unique<Kinematics>(scene);
      certifier = std::make_unique<BlendCertifier>(checker, *kinematics, options.clearance);
    }
    const BlendCertificate c = certifier->Certify(path[i - 1], path[i], path[i + 1], r);
    // Neighbouring blends on one segment: the controller would skip or refuse them.
    const bool overlaps = c.failure != BlendCertificate::Failure::kTooLarge &&
                          previous_corner == static_cast<int>(i) - 1 &&
                          !(previous_exit + c.enter < 1.0);
    const int overlapped = previous_corner;
    previous_corner = c.failure == BlendCertificate::Failure::kTooLarge ? -1 : static_cast<int>(i);
    previous_exit = c.exit;
    if (overlaps) {
      add("blend",
          at + "its blend would overlap the blend at waypoint " + std::to_string(overlapped) +
              " on the segment between them (the controller skips or refuses overlapping "
              "blends); export with a smaller r",
          static_cast<int>(i));
      continue;
    }
    if (c.min_clearance < report->min_clearance) {
      report->min_clearance = c.min_clearance;
      report->min_clearance_segment = static_cast<int>(i);
      report->min_clearance_s = 0.0;
      report->geom1 = c.geom1;
      report->geom2 = c.geom2;
    }
    if (c.certified) {
      ++report->blends;
      continue;
    }
    const std::string pair =
        c.geom1 >= 0 ? scene->GeomName(c.geom1) + " vs " + scene->GeomName(c.geom2) : "?";
    std::string why;
    switch (c.failure) {
      case BlendCertificate::Failure::kTooLarge:
        why =
            "a neighbouring waypoint lies inside the blend sphere (the controller cannot "
            "blend there)";
        break;
      case BlendCertificate::Failure::kTooClose:
        why = c.min_clearance < 0 ? "the blend cuts into an obstacle: " + pair +
                                        Format(" in contact (%.3f mm deep)", -c.min_clearance * 1e3)
                                  : "the blend comes closer than required: " + pair +
                                        Format(" %.3f mm apart, %.3f mm required",
                                               c.min_clearance * 1e3, options.clearance * 1e3);
        break;
      default:
        why = "the blend region cannot be certified against " + pair;
    }
    add("blend", at + why + "; export with r = 0 (stop at every waypoint) or a smaller r",
        static_cast<int>(i));
  }
}

// The tube send --follow lets the arm sweep, around every segment and the start box.
void CertifyFollowTube(const std::shared_ptr<const Scene>& scene, const ProgramMotion& motion,
                       const VerifyOptions& options, CollisionChecker& checker,
                       VerifyReport* report) {
  auto add = [&](std::string message, int segment) {
    report->violations.push_back({"follow_tube", std::move(message), segment});
  };
  const FollowTube& tube = *options.follow_tube;
  VerifyReport::FollowTubeReport& out = report->follow_tube.emplace();
  out.tube = tube;
  if (const std::string why = FollowTubeProblem(tube); !why.empty()) throw InputError(why);
  for (std::size_t i = 0; i < motion.blend.size(); ++i) {
    if (motion.blend[i] > 0) {
      add("the follow tube is certified around movej segments, and the motion blends (r > 0) at "
          "waypoint " +
              std::to_string(i) + ": export with r = 0",
          static_cast<int>(i));
      return;
    }
  }
  out.radii = FollowTubeRadii(motion, tube);
  out.clearance_bound = std::numeric_limits<double>::infinity();
  const std::int64_t before = checker.checks();
  auto pair = [&](int g1, int g2) {
    return g1 >= 0 ? scene->GeomName(g1) + " vs " + scene->GeomName(g2) : std::string("?");
  };
  auto advice = [&](double speed) {
    return Format(" (its peak joint speed %.3g rad/s: a tube of %g rad, ", speed, tube.tube) +
           Format("%g s of reaction and stopj(%g) sweep ", tube.Reaction(), tube.decel) +
           Format(
               "%.4f rad beyond the tube; a lower v, a shorter --follow-silence or "
               "--stop-deadline, or a narrower tube shrink it)",
               tube.StopTravel(speed));
  };
  bool ok = true;
  const Path& path = motion.path;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const TubeCertificate c =
        CertifyTube(checker, path[k], path[k + 1], out.radii.radius[k], options.clearance);
    if (c.certified) {
      out.clearance_bound = std::min(out.clearance_bound, c.clearance_bound);
      continue;
    }
    ok = false;
    add("segment " + std::to_string(k) +
            Format(": the follow tube of radius %.4f rad is not certified from s = ",
                   out.radii.radius[k]) +
            Format("%.6f: ", c.s) +
            (c.too_close ? "the path itself comes within the required clearance of "
                         : "the clearance there does not cover that radius against ") +
            pair(c.geom1, c.geom2) + advice(out.radii.speed[k]),
        static_cast<int>(k));
  }
  if (motion.guard) {
    const double half = motion.guard->tolerance + kStartGuardMargin + out.radii.start_radius;
    const BoxCertificate box = CertifyBox(checker, path.front(), half, options.clearance);
    if (box.certified) {
      out.clearance_bound = std::min(out.clearance_bound, box.clearance_bound);
    } else {
      ok = false;
      add(Format("the start box widened by the follow tube (half width %.4f rad) is not "
                 "certified: ",
                 half) +
              (box.too_close ? "a configuration in it comes within the required clearance of "
                             : "its bound falls short against ") +
              pair(box.geom1, box.geom2) + advice(out.radii.start_speed),
          0);
    }
  }
  out.certified = ok;
  out.checks = checker.checks() - before;
}

}  // namespace

VerifyReport Verify(const std::shared_ptr<const Scene>& scene, const Path& path,
                    const VerifyOptions& options) {
  return Verify(scene, ProgramMotion::Uniform(path, options.move), options);
}

VerifyReport Verify(const std::shared_ptr<const Scene>& scene, const ProgramMotion& motion,
                    const VerifyOptions& options) {
  const Path& path = motion.path;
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
  auto is_goal = [&](const JointVector& q) {
    if ((q - *options.goal).cwiseAbs().maxCoeff() <= 1e-9) return true;
    return std::any_of(options.more_goals.begin(), options.more_goals.end(),
                       [&](const JointVector& g) { return (q - g).cwiseAbs().maxCoeff() <= 1e-9; });
  };
  if (options.goal && !options.goal_anywhere && !is_goal(path.back())) {
    add("goal", "the last waypoint is not the problem's goal");
  }
  if (options.goal && options.goal_anywhere && std::none_of(path.begin(), path.end(), is_goal)) {
    add("goal", "no waypoint is the problem's goal");
  }
  if (options.goal_pose) {
    Kinematics kinematics(scene);
    const auto& g = *options.goal_pose;
    const Pose base_inv = scene->base_pose().Inverse();
    auto at_pose = [&](const JointVector& q) {
      const Pose p = base_inv * kinematics.FramePose(q, g.frame);
      return (p.pos - g.pose.pos).norm() <= 1e-6 && RotationDistance(p.rot, g.pose.rot) <= 1e-6;
    };
    if (!options.goal_anywhere && !at_pose(path.back())) {
      add("goal", "the last waypoint does not put " + g.frame.name + " at the problem's goal pose");
    }
    if (options.goal_anywhere && std::none_of(path.begin(), path.end(), at_pose)) {
      add("goal", "no waypoint puts " + g.frame.name + " at the problem's goal pose");
    }
  }
  if (const std::string why = motion.Inconsistency(); !why.empty()) {
    throw std::invalid_argument("Verify: the motion is inconsistent: " + why);
  }
  const double tolerance = motion.guard ? motion.guard->tolerance : 0.0;
  report.start_tolerance = tolerance;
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
  if (limits_ok) CertifyBlends(scene, motion, options, checker, &report);
  if (limits_ok && tolerance > 0) {
    const BoxCertificate& box = report.start_box.emplace(
        CertifyBox(checker, path.front(), tolerance + kStartGuardMargin, options.clearance));
    if (!box.certified) {
      const std::string pair =
          box.geom1 >= 0 ? scene->GeomName(box.geom1) + " vs " + scene->GeomName(box.geom2)
                         : std::string("?");
      const double largest = std::max(0.0, box.certifiable_half_width - kStartGuardMargin);
      add("start_guard",
          Format("the start guard lets the arm begin up to %g rad from the start on each joint, "
                 "and from there the first movej is not certified: ",
                 tolerance) +
              (box.too_close ? "a configuration that close comes within the required clearance ("
                             : "the bound on its clearance falls short (limited by ") +
              pair + Format("; the start's clearance is %.3f mm); ", box.centre_clearance * 1e3) +
              (largest > 0 ? Format("the start's clearance certifies a tolerance of %.6f rad "
                                    "(export --start-tolerance)",
                                    std::floor(largest * 1e6) / 1e6)
                           : std::string("the start leaves no room for a tolerance")),
          0);
    }
  }
  if (limits_ok && options.follow_tube) CertifyFollowTube(scene, motion, options, checker, &report);
  report.checks = checker.checks();

  const Timing timing = TimePath(path, motion.moves);
  report.duration = timing.duration + motion.sleep_s;
  if (tolerance > 0) {
    // The first movej, from the box's far corner (its longest move: the fastest and hardest).
    const JointVector corner = path.front() + JointVector::Constant(tolerance + kStartGuardMargin);
    const Timing approach = TimePath(Path{corner, path.front()}, motion.first_move);
    for (int i = 0; i < kArmJoints; ++i) {
      if (approach.peak_speed[i] > options.max_speed * (1 + 1e-12) ||
          approach.peak_accel[i] > options.max_accel * (1 + 1e-12)) {
        add("start_guard",
            scene->joint_names()[i] +
                Format(" reaches %.4g rad/s and %.4g rad/s^2 in the first movej from the start "
                       "guard's tolerance",
                       approach.peak_speed[i], approach.peak_accel[i]) +
                Format(", above the limits %.4g rad/s and %.4g rad/s^2", options.max_speed,
                       options.max_accel),
            0);
      }
    }
  }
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
