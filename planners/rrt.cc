#include "planners/rrt.h"

#include <algorithm>

#include "planners/registry.h"
#include "planners/tree.h"

namespace urplan {

SearchOutcome Rrt::Search(const SearchContext& context) {
  const PlannerOptions& options = context.options;
  const RrtSettings& s = settings_;
  const Scene& scene = context.motion.checker().scene();
  Tree tree(context.start);
  SearchOutcome out;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto done = [&] {
    if (options.keep_trees) out.trees = {tree.Export()};
    return out;
  };

  // The goal itself may be within the tolerance of the start.
  auto try_goal = [&](int node) {
    if ((tree.q(node) - context.goal).norm() > s.goal_tolerance) return false;
    int last = node;
    if (tree.q(node) != context.goal) {
      if (!context.motion.Valid(tree.q(node), context.goal)) return false;
      last = tree.Add(context.goal, node);
    }
    out.path = tree.PathToRoot(last);
    std::reverse(out.path.begin(), out.path.end());
    out.status = PlanStatus::kSolved;
    return true;
  };

  if (try_goal(0)) {
    out.nodes = tree.size();
    return done();
  }
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations) {
    if (context.TimeUp()) {
      out.status = PlanStatus::kTimeout;
      out.nodes = tree.size();
      return done();
    }
    const JointVector sample =
        unit(context.rng) < s.goal_bias ? context.goal : SampleUniform(scene, context.rng);
    int node = tree.Nearest(sample);
    for (int k = 0; k < s.max_extend_steps; ++k) {
      bool reached = false;
      const JointVector next = StepTowards(tree.q(node), sample, s.step, &reached);
      if (!context.motion.Valid(tree.q(node), next)) break;
      node = tree.Add(next, node);
      if (try_goal(node)) {
        ++out.iterations;
        out.nodes = tree.size();
        return done();
      }
      if (reached) break;
    }
  }
  out.status = PlanStatus::kMaxIterations;
  out.nodes = tree.size();
  return done();
}

void DescribeRrtSettings(RrtSettings& s, SettingsVisitor& v) {
  DescribeStepSetting(s.step, v);
  v.Real({"goal_tolerance", "--goal-tolerance", "RRT: distance [rad] to connect to the goal", 0.0,
          10.0, true},
         s.goal_tolerance);
  DescribeGoalBiasSetting(s.goal_bias, v);
  v.Integer({"max_extend_steps", "--max-extend-steps", "RRT: steps of one extension", 1, 1000},
            s.max_extend_steps);
}

}  // namespace urplan
