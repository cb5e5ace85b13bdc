#include "src/model/moveit_yaml.h"

#include <cmath>
#include <cstdio>

#include "src/platform/atomic_file.h"

namespace urplan::moveit_yaml {

[[noreturn]] void Where::Fail(const std::string& what) const {
  throw InputError(file + ": " + key + ": " + what);
}

YAML::Node Load(const std::string& path) {
  const std::string text = ReadFileBytes(path);
  try {
    YAML::Node doc = YAML::Load(text);
    if (!doc.IsMap()) throw InputError(path + ": not a YAML mapping (a MoveIt message)");
    return doc;
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not YAML: line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

double Number(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsScalar()) w.Fail("expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) w.Fail("expected a finite number, got " + n.as<std::string>());
    return v;
  } catch (const YAML::Exception&) {
    w.Fail("expected a number, got '" + n.as<std::string>() + "'");
  }
}

std::vector<double> Numbers(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsSequence()) w.Fail("expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(Number(n[i], w[i]));
  return out;
}

// geometry_msgs/Point: {x, y, z} or [x, y, z].
Eigen::Vector3d Point(const YAML::Node& n, const Where& w) {
  if (n && n.IsSequence()) {
    const std::vector<double> v = Numbers(n, w);
    if (v.size() != 3) w.Fail("expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
    return {v[0], v[1], v[2]};
  }
  if (!n || !n.IsMap()) w.Fail("expected a point {x, y, z}");
  return {Number(n["x"], w / "x"), Number(n["y"], w / "y"), Number(n["z"], w / "z")};
}

// geometry_msgs/Quaternion: {x, y, z, w} or [x, y, z, w]; unit within 1e-6 (then normalised).
Eigen::Quaterniond Orientation(const YAML::Node& n, const Where& w) {
  double x, y, z, qw;
  if (n && n.IsSequence()) {
    const std::vector<double> v = Numbers(n, w);
    if (v.size() != 4) w.Fail("expected 4 numbers [x, y, z, w], got " + std::to_string(v.size()));
    x = v[0], y = v[1], z = v[2], qw = v[3];
  } else {
    if (!n || !n.IsMap()) w.Fail("expected a quaternion {x, y, z, w}");
    x = Number(n["x"], w / "x"), y = Number(n["y"], w / "y"), z = Number(n["z"], w / "z");
    qw = Number(n["w"], w / "w");
  }
  Eigen::Quaterniond q(qw, x, y, z);
  if (std::abs(q.norm() - 1) > 1e-6) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", q.norm());
    w.Fail(std::string("a quaternion of norm ") + buf + ", not a unit one (1 within 1e-6)");
  }
  return q.normalized();
}

// geometry_msgs/Pose; an absent pose is the identity.
Eigen::Isometry3d PoseOf(const YAML::Node& n, const Where& w) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (!n) return t;
  if (!n.IsMap()) w.Fail("expected a pose {position, orientation}");
  if (n["position"]) t.translation() = Point(n["position"], w / "position");
  if (n["orientation"])
    t.linear() = Orientation(n["orientation"], w / "orientation").toRotationMatrix();
  return t;
}

JointValues JointState(const YAML::Node& n, const Where& w) {
  JointValues out;
  if (!n) return out;
  const YAML::Node names = n["name"], positions = n["position"];
  if (!names || !names.IsSequence()) (w / "name").Fail("expected a list of joint names");
  const std::vector<double> values = Numbers(positions, w / "position");
  if (values.size() != names.size()) {
    (w / "position")
        .Fail(std::to_string(values.size()) + " positions for " + std::to_string(names.size()) +
              " names");
  }
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i].as<std::string>()] = values[i];
  return out;
}

}  // namespace urplan::moveit_yaml
