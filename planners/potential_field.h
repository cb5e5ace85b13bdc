// A potential-field planner, as the report described it and as Choset et al. (Principles of
// Robot Motion, ch. 4) build it for arms: attractive forces pull control points (the link frame
// origins, the TCP and a point off the tool axis) towards where they are at the goal; repulsive
// forces push the nearest points of the arm away from every geom within the influence distance;
// torques are J^T F with J from mj_jac at each force's point. Normalised steps of bounded size,
// each validity-checked; a random walk out of local minima; joint-space attraction near the goal.
#pragma once

#include "planners/planner.h"
#include "planners/settings.h"

namespace urplan {

class PotentialField : public SearchAlgorithm {
 public:
  explicit PotentialField(const PotentialFieldSettings& settings = {}) : settings_(settings) {}
  SearchOutcome Search(const SearchContext& context) override;

 private:
  PotentialFieldSettings settings_;
};

// Its own settings (the pf settings), for the registry.
void DescribePotentialFieldSettings(PotentialFieldSettings& settings, SettingsVisitor& visitor);

}  // namespace urplan
