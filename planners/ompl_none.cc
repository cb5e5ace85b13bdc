// Builds without OMPL (libompl-dev absent): no OMPL planners.
#include "planners/ompl_planner.h"

namespace urplan {

bool HaveOmpl() { return false; }
std::vector<std::string> OmplPlannerNames() { return {}; }
std::vector<PlannerEntry> OmplPlannerEntries() { return {}; }

}  // namespace urplan
