// Joint configurations as users type them: "0,-90,90,0,0,0" on the command line, arrays in JSON.
#pragma once

#include <string>
#include <vector>

#include "src/core/pose.h"
#include "src/core/types.h"

namespace urplan {

// Parses six comma-separated finite numbers; degrees are converted to radians. `what` names the
// source in messages (e.g. "--q"). Throws InputError.
JointVector ParseJointList(const std::string& text, bool degrees, const std::string& what);

// Comma-separated numbers as typed (any count). Throws InputError for an empty or bad item.
std::vector<double> ParseNumbers(const std::string& text, const std::string& what);

// A point "X,Y,Z" of three finite numbers.
Eigen::Vector3d ParsePoint(const std::string& text, const std::string& what);

// Six finite numbers to a joint vector (radians), converting from degrees when asked.
JointVector ToJointVector(const std::vector<double>& values, bool degrees, const std::string& what);

// A pose as the pendant writes it, "p[x, y, z, rx, ry, rz]" (metres and a rotation vector,
// radians), or the six numbers alone; with `mm` x, y, z are millimetres. Throws InputError naming
// `what` for anything else: a count other than six, a value that is not a finite number, a
// rotation vector longer than 20 pi.
PendantPose ParsePendantPose(const std::string& text, bool mm, const std::string& what);
// The same checks on six numbers already read (a JSON array).
PendantPose ToPendantPose(const std::vector<double>& values, bool mm, const std::string& what);

// "base" or "world"; throws InputError naming `what`.
PoseFrame ParsePoseFrame(const std::string& text, const std::string& what);
const char* ToString(PoseFrame frame);

}  // namespace urplan
