#include "src/core/joint_input.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace urplan {

JointVector ToJointVector(const std::vector<double>& values, bool degrees,
                          const std::string& what) {
  if (values.size() != kArmJoints) {
    throw InputError(what + " has " + std::to_string(values.size()) +
                     " values; expected 6, one per arm joint");
  }
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(what + ": value " + std::to_string(i + 1) + " is not a finite number");
    }
    q[i] = degrees ? DegToRad(values[i]) : values[i];
  }
  return q;
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    const std::string where = what + ": value " + std::to_string(values.size() + 1);
    if (item.empty()) throw InputError(where + " is empty; expected comma-separated numbers");
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (end != item.c_str() + item.size() || errno == ERANGE) {
      throw InputError(where + " ('" + item + "') is not a number");
    }
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

Eigen::Vector3d ParsePoint(const std::string& text, const std::string& what) {
  const std::vector<double> v = ParseNumbers(text, what);
  if (v.size() != 3) {
    throw InputError(what + " has " + std::to_string(v.size()) + " values; expected X,Y,Z");
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i])) {
      throw InputError(what + ": value " + std::to_string(i + 1) + " is not a finite number");
    }
  }
  return {v[0], v[1], v[2]};
}

JointVector ParseJointList(const std::string& text, bool degrees, const std::string& what) {
  return ToJointVector(ParseNumbers(text, what), degrees, what);
}

PendantPose ParsePendantPose(const std::string& text, bool mm, const std::string& what) {
  std::string body = text;
  auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    const auto last = s.find_last_not_of(" \t\r\n");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  };
  body = trim(body);
  if (!body.empty() && (body[0] == 'p' || body[0] == 'P')) body = trim(body.substr(1));
  if (!body.empty() && body[0] == '[') {
    if (body.back() != ']') {
      throw InputError(what + " ('" + text +
                       "'): a '[' without its ']'; write p[x, y, z, rx, ry, rz]");
    }
    body = body.substr(1, body.size() - 2);
  } else if (body != trim(text) || body.find_first_of("[]") != std::string::npos) {
    throw InputError(what + " ('" + text + "'): expected p[x, y, z, rx, ry, rz]");
  }
  return ToPendantPose(ParseNumbers(body, what), mm, what);
}

PendantPose ToPendantPose(const std::vector<double>& v, bool mm, const std::string& what) {
  if (v.size() != 6) {
    throw InputError(what + " has " + std::to_string(v.size()) +
                     " values; expected 6: p[x, y, z, rx, ry, rz] (position" +
                     (mm ? " in mm" : " in m") + ", rotation vector in rad)");
  }
  PendantPose out;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(v[i])) {
      throw InputError(what + ": value " + std::to_string(i + 1) + " is not a finite number");
    }
    out[i] = i < 3 && mm ? v[i] * 1e-3 : v[i];
  }
  const double angle = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
  if (angle > 20 * kPi) {
    throw InputError(what + ": the rotation vector [" + std::to_string(v[3]) + ", " +
                     std::to_string(v[4]) + ", " + std::to_string(v[5]) + "] is " +
                     std::to_string(angle) +
                     " rad long; a rotation vector is the axis times the angle in radians "
                     "(at most 20 pi here; the pendant writes at most pi)");
  }
  return out;
}

PoseFrame ParsePoseFrame(const std::string& text, const std::string& what) {
  if (text == "base") return PoseFrame::kBase;
  if (text == "world") return PoseFrame::kWorld;
  throw InputError(what + " '" + text +
                   "' is not a frame: give base (the arm's base, as the pendant) or world");
}

const char* ToString(PoseFrame frame) { return frame == PoseFrame::kBase ? "base" : "world"; }

}  // namespace urplan
