// Basic types shared by the whole library: joint vectors and the two kinds of error.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace urplan {

// Number of arm joints urplan plans for.
inline constexpr int kArmJoints = 6;

// A configuration of the arm's six joints, in radians, in the arm's joint order.
using JointVector = Eigen::Matrix<double, kArmJoints, 1>;

// Bad input from the user (file, field, value): the CLI exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file the user named does not exist (the CLI: bad input, status 2; Python: FileNotFoundError).
class MissingFileError : public InputError {
 public:
  using InputError::InputError;
};

// Rendering cannot start or go on (no EGL display, no ffmpeg, a size the GL cannot make); the
// message says what to install or change. The CLI treats it as bad input (status 2).
class RenderError : public InputError {
 public:
  using InputError::InputError;
};

// The radian/degree conversions, for the edges of the program only.
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// "a, b, c" for messages; "(none)" when there is nothing to list.
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out.empty() ? "(none)" : out;
}

}  // namespace urplan
