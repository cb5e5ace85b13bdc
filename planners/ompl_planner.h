// OMPL's planners (Debian libompl-dev) behind our planner interface, for side-by-side
// comparison: the same CollisionChecker for states and our MotionValidator (the same edge
// resolution, the same padding) for edges, so that the comparison measures planning, not
// checking. OMPL's own simplifySolution post-processes; PlanPath certifies the result as it does
// for every planner. OMPL's random generator is process-global: the first OMPL search of a
// process seeds it with its seed, so an OMPL run is reproducible only as a process's first. Names:
// "ompl:RRTConnect", "ompl:RRT", "ompl:RRTstar", "ompl:BITstar".
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planners/planner.h"
#include "planners/registry.h"

namespace urplan {

// The OMPL planners this build has (empty without OMPL).
std::vector<std::string> OmplPlannerNames();
bool HaveOmpl();

// Their registry entries (planners/registry.h).
std::vector<PlannerEntry> OmplPlannerEntries();

// OMPL's code (planners/ompl_search.cc) is apart from the rest: a program links it in, or the
// first ompl:* planner made loads the module liburplan_ompl.so (the urplan command: OMPL and Boost
// are not loaded for the commands that do not use them). Either way it registers its factory.
using OmplFactory = std::unique_ptr<SearchAlgorithm> (*)(const std::string& name,
                                                         const OmplSettings& settings);
void SetOmplFactory(OmplFactory make);
// The named OMPL planner; loads the module first where needed. InputError when it cannot be
// loaded (naming where it was looked for).
std::unique_ptr<SearchAlgorithm> MakeOmplSearch(const std::string& name,
                                                const OmplSettings& settings);

}  // namespace urplan
