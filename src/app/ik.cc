#include "src/app/ik.h"

#include <algorithm>
#include <map>

#include "src/app/check.h"
#include "src/io/trajectory_file.h"

namespace urplan {

Tcp TargetFrame(const Scene& scene, const std::string& site) {
  if (site.empty()) return scene.tcp();
  const std::optional<Tcp> tcp = ResolveTcp(scene.model(), site);
  if (!tcp) {
    throw InputError("the frame '" + site + "' is neither a site nor a body of " + scene.path() +
                     "; " + TcpCandidates(scene.model()));
  }
  return *tcp;
}

Pose WorldToBase(const Scene& scene, const Pose& world) {
  return scene.base_pose().Inverse() * world;
}

Pose TargetInBase(const Scene& scene, const PoseTarget& target) {
  const Pose pose = FromPendant(target.pose);
  return target.frame == PoseFrame::kBase ? pose : WorldToBase(scene, pose);
}

int IkReport::valid_count() const {
  return static_cast<int>(std::count_if(candidates.begin(), candidates.end(),
                                        [](const IkCandidate& c) { return c.valid; }));
}

IkReport SolvePose(const std::shared_ptr<const Scene>& scene, const PoseTarget& target,
                   CollisionChecker& checker, const IkOptions& options) {
  IkReport report;
  const Tcp frame = TargetFrame(*scene, target.site);
  report.frame_name = frame.name;
  InverseKinematics ik(scene, frame);
  report.outcome = ik.Solve(TargetInBase(*scene, target), options);
  // 2 pi copies place every geom where their branch's first solution does: checked once.
  std::map<int, IkCandidate> by_branch;
  for (const IkSolution& s : report.outcome.solutions) {
    IkCandidate c;
    auto known = by_branch.find(s.branch);
    if (known == by_branch.end()) {
      ConfigurationCheck check = CheckConfiguration(checker, s.q);
      c.valid = check.valid;
      c.clearance = check.clearance;
      c.contacts = std::move(check.contacts);
      by_branch[s.branch] = c;
    } else {
      c = known->second;
    }
    c.q = s.q;
    c.branch = s.branch;
    c.distance = (s.q - options.near).norm();
    report.candidates.push_back(std::move(c));
  }
  std::stable_sort(report.candidates.begin(), report.candidates.end(),
                   [](const IkCandidate& a, const IkCandidate& b) {
                     if (a.valid != b.valid) return a.valid;
                     return a.distance < b.distance;
                   });
  return report;
}

nlohmann::ordered_json ToJson(const Scene& scene, const PoseTarget& target,
                              const IkReport& report) {
  nlohmann::ordered_json out;
  out["pose"] = target.pose;
  out["frame"] = ToString(target.frame);
  out["site"] = report.frame_name;
  out["method"] = report.outcome.closed_form ? "closed-form" : "numeric";
  out["singular"] = report.outcome.singular;
  nlohmann::ordered_json solutions = nlohmann::ordered_json::array();
  for (const IkCandidate& c : report.candidates) {
    nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
    for (const Contact& k : c.contacts) contacts.push_back(ContactJson(scene, k));
    solutions.push_back({{"q", JointsJson(c.q)},
                         {"branch", c.branch},
                         {"valid", c.valid},
                         {"clearance", c.clearance},
                         {"contacts", contacts}});
  }
  out["solutions"] = solutions;
  return out;
}

}  // namespace urplan
