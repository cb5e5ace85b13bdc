// Certifies a straight TCP line (URScript movel) continuously: the joints follow the inverse
// kinematics of the line on the branch it starts on (src/kinematics/line_path.h), a curve in joint
// space, not a segment. The line is cut into pieces; on each piece [a, b] the curve q(s) is proved
// to stay within a tube around the chord from q(a) to q(b), and the chord is certified (Certifier)
// with the padding plus what the tube can add to any pair's distance. Together: every
// configuration the controller passes through keeps the padding, between samples too.
//
// The tube. Along the line the twist V per unit of s is constant, so q' = J(q)^-1 V where J is the
// frame's 6 x 6 Jacobian. For a hinge arm, |dJ/dq_j| is bounded by the frame's reach from each
// joint (Scene::tcp_reach), which gives a Lipschitz constant L of J (spectral norm, per radian).
// In a ball of radius R around the chord's midpoint m, the smallest singular value is at least
// sigma_lo = sigma(m) - L R, and two values of q' differ by at most osc = L |V| 2R / sigma_lo^2.
// Starting from q(a) with q'(a) known, the curve cannot leave a tube of radius r around the
// chord while h (osc + |q'(a) - chord slope|) < r (h = b - a); it then ends at q(b) and its
// deviation from the chord is at most (h / 2) osc in joints (2-norm), and at most W times that in
// any pair's distance (W: the largest |motion_weight| of the scene's pairs). The same bounds give
// the joint limits (the chord's ends kept inside by the deviation) and the joint speeds at the
// tool speed. A piece that does not meet them is halved, within a budget of pieces.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/certify/certifier.h"
#include "src/collision/collision_checker.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/kinematics/line_path.h"

namespace urplan {

struct LineCertifyOptions {
  double padding = 0.001;  // metres every configuration keeps
  // Below this bound on the smallest singular value anywhere on the line: refused (singularity).
  double min_singular_value = 0.01;
  double tool_speed = 0.25;      // m/s (movel's v); a pure rotation: rad/s
  double max_joint_speed = kPi;  // rad/s
  int max_pieces = 200000;
};

struct LineCertificate {
  bool certified = false;
  std::string refusal;      // why not, naming where: "at s = 0.42 (21 mm along it): ..."
  double refused_s = -1.0;  // where
  // The pieces: their ends (s, 0 first and 1 last) and the joints there (exact inverse
  // kinematics on the line's branch). The curve between two ends stays within `deviation`.
  std::vector<double> s;
  Path q;
  double max_deviation = 0.0;           // radians (2-norm), over the pieces
  double max_distance_deviation = 0.0;  // metres: what the tube can take off any pair's distance
  double min_clearance = 0.0;           // lower bound over the whole curve (metres)
  double min_singular_value = 0.0;      // lower bound over the whole curve
  double max_joint_speed = 0.0;         // upper bound (rad/s) at the tool speed
  std::int64_t checks = 0;              // configurations the chords' certificates queried
};

// `line` as BuildLine made it (its samples are the first pieces); `ik` the scene's TCP frame
// (the one BuildLine used). `from`/`to`: the line's poses in the base frame.
LineCertificate CertifyLine(CollisionChecker& checker, const InverseKinematics& ik,
                            const Pose& from, const Pose& to, const LinePath& line,
                            const LineCertifyOptions& options);

// The Lipschitz constant L above for the scene's arm and TCP (per radian, spectral norm).
double JacobianLipschitz(const Scene& scene);

}  // namespace urplan
