// OMPL's planners behind SearchAlgorithm (planners/ompl_planner.h). Built apart from the rest:
// into the module liburplan_ompl.so, which the urplan command loads only when an ompl:* planner
// is asked for (OMPL and its Boost libraries cost a command ~5 ms of start-up), and linked in
// directly where start-up does not matter (the Python module, the tests). Either way the factory
// registers itself when this file's objects are loaded.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "planners/ompl_planner.h"

namespace urplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

JointVector ToJoints(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) q[i] = v->values[i];
  return q;
}

// Edges are checked by our MotionValidator: the same resolution as our planners.
class EdgeValidator : public ob::MotionValidator {
 public:
  EdgeValidator(const ob::SpaceInformationPtr& si, urplan::MotionValidator& motion)
      : ob::MotionValidator(si), motion_(motion) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool ok = motion_.Valid(ToJoints(a), ToJoints(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    // Used by a few planners only: bisect for the last valid state on the edge.
    if (checkMotion(a, b)) return true;
    const JointVector qa = ToJoints(a), qb = ToJoints(b);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 20; ++i) {
      const double mid = (lo + hi) / 2;
      std::lock_guard<std::mutex> lock(mutex_);
      (motion_.Valid(qa, qa + mid * (qb - qa)) ? lo : hi) = mid;
    }
    last_valid.second = lo;
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, lo, last_valid.first);
    return false;
  }

 private:
  urplan::MotionValidator& motion_;
  mutable std::mutex mutex_;  // one MotionValidator (one mjData) behind it
};

class OmplSearch : public SearchAlgorithm {
 public:
  OmplSearch(std::string name, const OmplSettings& settings)
      : name_(std::move(name)), settings_(settings) {}

  SearchOutcome Search(const SearchContext& context) override {
    static std::once_flag quiet;
    std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
    // OMPL's generator is process-global and takes a seed only before its first use: the first
    // OMPL search of a process seeds it, and later ones continue its sequence.
    static std::once_flag seeded;
    std::call_once(
        seeded, [&] { ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(context.options.seed)); });
    const Scene& scene = context.motion.checker().scene();
    auto space = std::make_shared<ob::RealVectorStateSpace>(kArmJoints);
    ob::RealVectorBounds bounds(kArmJoints);
    for (int i = 0; i < kArmJoints; ++i) {
      bounds.setLow(i, scene.lower()[i]);
      bounds.setHigh(i, scene.upper()[i]);
    }
    space->setBounds(bounds);
    setup_ = std::make_unique<og::SimpleSetup>(space);
    og::SimpleSetup& setup = *setup_;
    const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
    MotionValidator& motion = context.motion;
    setup.setStateValidityChecker([this, &motion](const ob::State* s) {
      std::lock_guard<std::mutex> lock(mutex_);
      return motion.checker().IsValid(ToJoints(s));
    });
    si->setMotionValidator(std::make_shared<EdgeValidator>(si, motion));
    ob::ScopedState<> start(space), goal(space);
    for (int i = 0; i < kArmJoints; ++i) {
      start[i] = context.start[i];
      goal[i] = context.goal[i];
    }
    setup.setStartAndGoalStates(start, goal);
    const double step = settings_.step;
    if (name_ == "ompl:RRTConnect") {
      auto p = std::make_shared<og::RRTConnect>(si);
      p->setRange(step);
      setup.setPlanner(p);
    } else if (name_ == "ompl:RRT") {
      auto p = std::make_shared<og::RRT>(si);
      p->setGoalBias(settings_.goal_bias);
      setup.setPlanner(p);
    } else if (name_ == "ompl:RRTstar") {
      setup.setPlanner(std::make_shared<og::RRTstar>(si));
    } else {
      setup.setPlanner(std::make_shared<og::BITstar>(si));
    }
    setup.setup();
    SearchOutcome out;
    // Optimising planners (RRT*, BIT*) search until told to stop: stop them at 80 % of the time
    // left, so that simplification and certification fit in the time limit.
    const auto deadline = context.stop.deadline();
    const auto now = std::chrono::steady_clock::now();
    const double seconds = deadline == std::chrono::steady_clock::time_point::max()
                               ? 86400.0
                               : 0.8 * std::chrono::duration<double>(deadline - now).count();
    // The deadline, and the (global, shared) time check: OMPL's own is a wall-clock duration.
    // A CPU-time limit likewise: 80 % of this thread's CPU time left.
    const double cpu_left = context.stop.cpu_seconds_left();
    const StopCondition cpu = std::isfinite(cpu_left)
                                  ? StopCondition::AfterThreadCpu(0.8 * cpu_left)
                                  : StopCondition::Never();
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(std::max(seconds, 0.0)),
        ob::PlannerTerminationCondition([&] { return context.TimeUp() || cpu(); }));
    const ob::PlannerStatus status = setup.solve(ptc);
    ob::PlannerData data(si);
    setup.getPlannerData(data);
    out.nodes = data.numVertices();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      out.status = PlanStatus::kTimeout;
      out.message = std::string("OMPL: ") + status.asString();
      return out;
    }
    out.path = ToPath(setup.getSolutionPath(), context);
    out.status = PlanStatus::kSolved;
    return out;
  }

  // OMPL's simplifySolution of the path Search found.
  bool CertifiedEdges() const override { return false; }
  std::optional<Path> PostProcess(const SearchContext& context) override {
    if (!setup_ || !setup_->haveSolutionPath()) return std::nullopt;
    setup_->simplifySolution(ob::PlannerTerminationCondition([&] { return context.TimeUp(); }));
    return ToPath(setup_->getSolutionPath(), context);
  }

 private:
  static Path ToPath(const og::PathGeometric& p, const SearchContext& context) {
    Path path;
    for (std::size_t i = 0; i < p.getStateCount(); ++i) path.push_back(ToJoints(p.getState(i)));
    // OMPL's own interpolation is not exact at the ends: use the problem's start and goal.
    if (!path.empty()) {
      path.front() = context.start;
      path.back() = context.goal;
    }
    return path;
  }

  std::string name_;
  OmplSettings settings_;
  std::unique_ptr<og::SimpleSetup> setup_;  // the last Search's, for PostProcess
  std::mutex mutex_;
};

std::unique_ptr<SearchAlgorithm> MakeOmpl(const std::string& name, const OmplSettings& settings) {
  return std::make_unique<OmplSearch>(name, settings);
}

[[maybe_unused]] const bool registered = (SetOmplFactory(&MakeOmpl), true);

}  // namespace
}  // namespace urplan
