// Post-processing of planned paths. A UR5 running movej with r = 0 stops at every waypoint, so
// fewer waypoints mean fewer stops. Every segment a step creates is checked with the motion
// validator, and no step makes the path longer.
#pragma once

#include <chrono>
#include <cstdint>
#include <random>

#include "src/certify/motion_validator.h"
#include "src/core/path.h"
#include "src/core/stop_condition.h"

namespace urplan {

// The report's rule: delete a waypoint whose two neighbours see each other (their straight
// segment is valid), repeated until no waypoint can go.
Path RemoveVisibleWaypoints(const Path& path, MotionValidator& motion, const StopCondition& stop);

// Greedy pruning: from each kept waypoint, jump to the farthest later waypoint it sees. Blocked
// tries fail fast (bisection meets the obstacle early), so this costs little more than checking
// the result once.
Path PruneToFarthestVisible(const Path& path, MotionValidator& motion, const StopCondition& stop);

// Randomised shortcutting: `attempts` times, pick two points on the path (anywhere on its
// segments) and replace what lies between them by the straight segment when that is valid.
Path Shortcut(const Path& path, MotionValidator& motion, std::mt19937_64& rng, int attempts,
              const StopCondition& stop, double min_gain = 1e-3);

// Deletes waypoints that lie on the straight line between their neighbours (same direction
// within `tolerance` radians); the path is unchanged as a set of configurations.
Path RemoveCollinear(const Path& path, double tolerance = 1e-9);

// All in order: greedy pruning, the report's rule, shortcutting, the report's rule again,
// collinear removal. Stops early (with a valid, not longer path) when the deadline passes.
Path Smooth(const Path& path, MotionValidator& motion, std::mt19937_64& rng, int attempts,
            const StopCondition& stop);

}  // namespace urplan
