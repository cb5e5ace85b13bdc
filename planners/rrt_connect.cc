#include "planners/rrt_connect.h"

#include <algorithm>

#include "planners/registry.h"
#include "planners/tree.h"

namespace urplan {
namespace {

enum class Extension { kTrapped, kAdvanced, kReached };

// One step of the tree from its node nearest to `target`; `node` gets the new node. Lazy: only
// the new configuration is checked here; the edge to it is checked when a path uses it.
Extension Extend(Tree& tree, const JointVector& target, double step, MotionValidator& motion,
                 int* node) {
  const int near = tree.Nearest(target);
  bool reached = false;
  const JointVector next = StepTowards(tree.q(near), target, step, &reached);
  if (!motion.checker().IsValid(next)) return Extension::kTrapped;
  *node = tree.Add(next, near);
  return reached ? Extension::kReached : Extension::kAdvanced;
}

// Checks the unchecked edges from `node` back to the root; an invalid one is cut off with all
// that grew from it. Returns whether the whole branch is valid.
bool CheckBranch(Tree& tree, int node, MotionValidator& motion) {
  std::vector<int> branch;
  for (int n = node; tree.parent(n) >= 0; n = tree.parent(n)) branch.push_back(n);
  // From the root outwards: a cut near the root removes the most invalid growth at once.
  for (auto it = branch.rbegin(); it != branch.rend(); ++it) {
    const int n = *it;
    if (tree.edge_checked(n)) continue;
    if (!motion.ValidBetweenValid(tree.q(tree.parent(n)), tree.q(n))) {
      tree.RemoveSubtree(n);
      return false;
    }
    tree.set_edge_checked(n);
  }
  return true;
}

}  // namespace

SearchOutcome RrtConnect::Search(const SearchContext& context) {
  const PlannerOptions& options = context.options;
  const double step = settings_.step;
  const Scene& scene = context.motion.checker().scene();
  Tree from_start(context.start);
  Tree from_goal(context.goals.empty() ? std::vector<JointVector>{context.goal} : context.goals);
  Tree* a = &from_start;
  Tree* b = &from_goal;
  SearchOutcome out;
  auto nodes = [&] { return static_cast<std::int64_t>(from_start.size() + from_goal.size()); };
  auto done = [&] {
    if (options.keep_trees) out.trees = {from_start.Export(), from_goal.Export()};
    return out;
  };

  // A free straight line needs no tree.
  for (int root = 0; root < from_goal.size(); ++root) {
    if (context.motion.Valid(context.start, from_goal.q(root))) {
      out.status = PlanStatus::kSolved;
      out.path = {context.start, from_goal.q(root)};
      out.nodes = nodes();
      return done();
    }
  }
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations) {
    if (context.TimeUp()) {
      out.status = PlanStatus::kTimeout;
      out.nodes = nodes();
      return done();
    }
    const JointVector sample = SampleUniform(scene, context.rng);
    int added = -1;
    if (Extend(*a, sample, step, context.motion, &added) != Extension::kTrapped) {
      // Connect: b steps towards the new node until it reaches it or is blocked.
      const JointVector target = a->q(added);
      int reached_node = -1;
      Extension e = Extension::kAdvanced;
      while (e == Extension::kAdvanced && !context.TimeUp()) {
        e = Extend(*b, target, step, context.motion, &reached_node);
      }
      // The trees meet: the path counts once every edge on it is checked.
      if (e == Extension::kReached && CheckBranch(*a, added, context.motion) &&
          CheckBranch(*b, reached_node, context.motion)) {
        Path to_a = a->PathToRoot(added), to_b = b->PathToRoot(reached_node);
        // to_a runs from the meeting node back to a's root, to_b likewise for b.
        std::reverse(to_a.begin(), to_a.end());
        to_a.insert(to_a.end(), to_b.begin() + 1, to_b.end());
        if (a != &from_start) std::reverse(to_a.begin(), to_a.end());
        out.status = PlanStatus::kSolved;
        out.path = std::move(to_a);
        ++out.iterations;
        out.nodes = nodes();
        return done();
      }
    }
    std::swap(a, b);
  }
  out.status = PlanStatus::kMaxIterations;
  out.nodes = nodes();
  return done();
}

void DescribeRrtConnectSettings(RrtConnectSettings& s, SettingsVisitor& v) {
  DescribeStepSetting(s.step, v);
}

}  // namespace urplan
