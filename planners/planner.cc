#include "planners/planner.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "planners/registry.h"
#include "planners/smoother.h"
#include "src/certify/certifier.h"
#include "src/certify/edge_certifier.h"

namespace urplan {
namespace {

using Clock = std::chrono::steady_clock;

// Quick rejection of shortcuts: samples this many times the edge resolution apart.
constexpr double kQuickReject = 8.0;

double MillisecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string Millimetres(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f mm", metres * 1000.0);
  return buf;
}

// For a contact with a mesh geom: that MuJoCo collides it as its convex hull, and the command
// that collides it as convex pieces instead (a piece of a decomposed mesh, "NAME_pieceK", is one).
std::string HullHint(const mjModel* m, int g1, int g2) {
  for (int g : {g1, g2}) {
    if (m->geom_type[g] != mjGEOM_MESH) continue;
    const char* name = mj_id2name(m, mjOBJ_MESH, m->geom_dataid[g]);
    const std::string mesh = name ? name : "";
    if (mesh.find("_piece") != std::string::npos) continue;
    return "; the contact is with the convex hull of mesh '" + mesh +
           "' (MuJoCo collides a mesh as its hull): if the mesh is not convex, `urplan model "
           "decompose SCENE --out PIECES.xml` collides it as convex pieces that contain it";
  }
  return "";
}

// Why `q` cannot be a start or goal, or empty when it can.
std::string ProblemWithEndpoint(const std::string& what, const JointVector& q,
                                CollisionChecker& exact, double padding) {
  const Scene& scene = exact.scene();
  const auto violations = scene.LimitViolations(q);
  if (!violations.empty()) {
    return what + " is outside the joint limits: " + scene.DescribeViolation(violations[0], true) +
           (scene.LooksLikeDegrees(q) ? " (its values look like degrees: as degrees they are "
                                        "within the limits; --deg, or \"degrees\": true in a "
                                        "problem file)"
                                      : "");
  }
  const auto contacts = exact.Contacts(q);
  if (!contacts.empty()) {
    const Contact& c = contacts.front();
    return what + " is in collision: " + scene.GeomName(c.geom1) + " vs " +
           scene.GeomName(c.geom2) + " (" + Millimetres(-c.dist) + " deep)" +
           HullHint(scene.model(), c.geom1, c.geom2);
  }
  Contact nearest;
  const double clearance = exact.Clearance(q, padding + 1e-3, &nearest);
  if (clearance < padding) {
    return what + " is " + Millimetres(clearance) + " from touching (" +
           scene.GeomName(nearest.geom1) + " vs " + scene.GeomName(nearest.geom2) +
           "), inside the planning padding of " + Millimetres(padding) + " (lower the padding)";
  }
  return "";
}

}  // namespace

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kMaxIterations:
      return "max_iterations";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kUncertified:
      return "uncertified";
  }
  return "unknown";
}

JointVector SampleUniform(const Scene& scene, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) {
    q[i] = std::uniform_real_distribution<double>(scene.lower()[i], scene.upper()[i])(rng);
  }
  return q;
}

PlanResult PlanPath(const std::string& planner, const std::shared_ptr<const Scene>& scene,
                    const JointVector& start, const JointVector& goal,
                    const PlannerOptions& options) {
  return PlanPath(planner, scene, start, std::vector<JointVector>{goal}, options);
}

PlanResult PlanPath(const std::string& planner, const std::shared_ptr<const Scene>& scene,
                    const JointVector& start, const std::vector<JointVector>& goals,
                    const PlannerOptions& options) {
  std::unique_ptr<SearchAlgorithm> algorithm = MakeSearchAlgorithm(planner, options);
  std::mt19937_64 rng(options.seed);
  return Solve(*algorithm, start, goals, scene, options, rng);
}

PlanResult Solve(SearchAlgorithm& algorithm_ref, const JointVector& start,
                 const std::vector<JointVector>& all_goals,
                 const std::shared_ptr<const Scene>& scene, const PlannerOptions& options,
                 std::mt19937_64& rng) {
  if (all_goals.empty()) throw std::invalid_argument("Solve: no goal");
  const auto t0 = Clock::now();
  StopCondition stop = StopCondition::After(options.time_limit) || options.stop;
  if (options.cpu_time_limit > 0)
    stop = stop || StopCondition::AfterThreadCpu(options.cpu_time_limit);
  SearchAlgorithm* const algorithm = &algorithm_ref;
  CheckerOptions padded_options;
  padded_options.padding = options.padding;
  CollisionChecker padded(scene, padded_options);
  CollisionChecker exact(scene);
  // Edges certified to keep the padding (the same checker, so the same mjData) for the searches
  // that ask for it (SearchAlgorithm::CertifiedEdges), sampled at the resolution for the others.
  EdgeCertifier edges(padded, options.padding);
  MotionValidator motion(padded, options.resolution,
                         algorithm->CertifiedEdges() ? &edges : nullptr);
  // Long segments (the straight line, shortcuts) are mostly blocked: coarse samples refuse most
  // of them before a certificate is attempted.
  motion.set_quick_reject(kQuickReject);

  PlanResult result;
  // Each phase's figures: from the end of the previous one to now.
  auto phase_start = t0;  // the search phase includes the setup and the endpoint checks
  std::int64_t checks_before = 0, queries_before = 0;
  // The phases in order; `current` is the one running (null after the last).
  PhaseStats* const phases[] = {&result.stats.search, &result.stats.smoothing,
                                &result.stats.certification, nullptr};
  PhaseStats* const* current = phases;
  auto end_phase = [&](PhaseStats& phase) {
    while (*current && *current != &phase) ++current;  // phases skipped cost nothing
    if (*current) ++current;
    const auto now = Clock::now();
    phase.ms = std::chrono::duration<double, std::milli>(now - phase_start).count();
    const std::int64_t checks = padded.checks() + exact.checks();
    const std::int64_t queries = padded.distance_queries() + exact.distance_queries();
    phase.checks = checks - checks_before;
    phase.distance_queries = queries - queries_before;
    checks_before = checks;
    queries_before = queries;
    phase_start = now;
  };
  auto finish = [&](PlanStatus status, std::string message) {
    if (*current) end_phase(**current);
    result.status = status;
    result.message = std::move(message);
    result.stats.checks = padded.checks() + exact.checks();
    result.stats.distance_queries = padded.distance_queries() + exact.distance_queries();
    result.stats.total_ms = MillisecondsSince(t0);
    result.stats.raw_waypoints = static_cast<int>(result.raw_path.size());
    result.stats.raw_length = PathLength(result.raw_path);
    result.stats.waypoints = static_cast<int>(result.path.size());
    result.stats.length = PathLength(result.path);
    return result;
  };

  if (auto why = ProblemWithEndpoint("start", start, exact, options.padding); !why.empty()) {
    return finish(PlanStatus::kInvalidStart, why);
  }
  std::vector<JointVector> goals = all_goals;
  // Several goals are alternatives: the invalid ones are left out, and only when every one is
  // invalid is the goal invalid (the first one's reason given). A search that grows toward one
  // goal takes the first valid one.
  {
    std::vector<JointVector> valid;
    std::string first_why;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const std::string what = goals.size() == 1 ? "goal" : "goal " + std::to_string(i + 1);
      auto why = ProblemWithEndpoint(what, goals[i], exact, options.padding);
      if (why.empty()) {
        valid.push_back(goals[i]);
      } else if (first_why.empty()) {
        first_why = why;
      }
    }
    if (valid.empty()) {
      return finish(PlanStatus::kInvalidGoal, goals.size() == 1
                                                  ? first_why
                                                  : "all " + std::to_string(goals.size()) +
                                                        " goals are invalid; " + first_why);
    }
    goals = std::move(valid);
    if (!algorithm->MultipleGoals()) goals.resize(1);
  }

  SearchContext context{start, goals.front(), options, motion, rng, stop, goals};
  SearchOutcome outcome = algorithm->Search(context);
  end_phase(result.stats.search);
  result.stats.plan_ms = result.stats.search.ms;
  result.stats.iterations = outcome.iterations;
  result.stats.nodes = outcome.nodes;
  result.stats.escapes = outcome.escapes;
  result.raw_path = outcome.path;
  result.trees = std::move(outcome.trees);
  if (outcome.status != PlanStatus::kSolved) {
    const std::string why = outcome.status == PlanStatus::kTimeout
                                ? "no path found within the time limit"
                                : "no path found within the iteration limit";
    std::string message = why + " (" + std::to_string(outcome.iterations) + " iterations, " +
                          std::to_string(outcome.nodes) + " nodes)";
    if (!outcome.message.empty()) message += "; " + outcome.message;
    return finish(outcome.status, message);
  }

  Path path;
  if (!options.smooth) {
    path = RemoveCollinear(outcome.path);
  } else if (std::optional<Path> own = algorithm->PostProcess(context)) {
    path = std::move(*own);
  } else {
    // The shared post-processing certifies every segment it makes, whatever the search did.
    motion.set_certifier(&edges);
    path = Smooth(outcome.path, motion, rng, options.shortcut_attempts, stop);
  }
  end_phase(result.stats.smoothing);

  // Certify every segment on the true (unpadded) geometry: samples alone prove nothing between
  // them. A post-processed segment can dip into an obstacle between its padded samples; then the
  // post-processing runs again (the same generator, so the same seed gives the same result), and
  // last the search's own path is tried, before the plan is called uncertified.
  Certifier certifier(exact);
  double min_clearance = std::numeric_limits<double>::infinity();
  SegmentCertificate failed;
  std::size_t failed_segment = 0;
  auto certify = [&](const Path& candidate) {
    min_clearance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < candidate.size(); ++i) {
      // A segment the search or the post-processing certified (keeping the padding) is not
      // walked again; the others are, on the unpadded geometry.
      std::optional<SegmentCertificate> known = edges.Known(candidate[i - 1], candidate[i]);
      const SegmentCertificate c = known && known->certified
                                       ? *known
                                       : certifier.Certify(candidate[i - 1], candidate[i], stop);
      if (!c.certified) {
        failed = c;
        failed_segment = i - 1;
        return false;
      }
      min_clearance = std::min(min_clearance, c.min_clearance);
    }
    return true;
  };
  constexpr int kRepairs = 3;
  bool certified = certify(path);
  for (int repair = 0; !certified && repair < kRepairs && options.smooth; ++repair) {
    if (failed.failure == SegmentCertificate::Failure::kTimeUp) break;
    Path again = repair + 1 < kRepairs
                     ? Smooth(outcome.path, motion, rng, options.shortcut_attempts, stop)
                     : RemoveCollinear(outcome.path);
    if (certify(again)) {
      path = std::move(again);
      certified = true;
    }
  }
  if (!certified) {
    if (failed.failure == SegmentCertificate::Failure::kTimeUp) {
      return finish(PlanStatus::kTimeout, "the time limit ran out while certifying the path");
    }
    return finish(PlanStatus::kUncertified,
                  "segment " + std::to_string(failed_segment) +
                      " of the path could not be certified: " + scene->GeomName(failed.geom1) +
                      " vs " + scene->GeomName(failed.geom2) + " at " +
                      Millimetres(failed.min_clearance) + ", s = " + std::to_string(failed.s));
  }
  end_phase(result.stats.certification);
  result.path = std::move(path);
  result.stats.min_clearance = min_clearance;
  return finish(PlanStatus::kSolved, "");
}

}  // namespace urplan
