// Builds without OMPL (libompl-dev absent): no OMPL planners.
#include "planners/ompl_planner.h"

namespace urplan {

bool HaveOmpl() { return false; }
std::vector<std::string> OmplPlannerNames() { return {}; }
std::unique_ptr<SearchAlgorithm> MakeOmplSearch(const std::string&) { return nullptr; }

}  // namespace urplan
