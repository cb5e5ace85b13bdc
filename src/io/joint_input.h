// Joint configurations as users type them: "0,-90,90,0,0,0" on the command line, arrays in JSON.
#pragma once

#include <string>
#include <vector>

#include "src/types.h"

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

}  // namespace urplan
