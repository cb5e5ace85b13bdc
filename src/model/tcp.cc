#include "src/model/tcp.h"

#include <vector>

#include "src/core/joint_input.h"
#include "src/core/types.h"

namespace urplan {
namespace {

std::vector<std::string> Names(const mjModel* m, mjtObj type, int first, int count) {
  std::vector<std::string> out;
  for (int i = first; i < count; ++i) {
    const char* name = mj_id2name(m, type, i);
    if (name && *name) out.push_back(name);
  }
  return out;
}

}  // namespace

Eigen::Vector3d Tcp::WorldPoint(const mjData* d) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(d->xmat + 9 * body);
  return Eigen::Vector3d(d->xpos + 3 * body) + xmat * pos;
}

Pose Tcp::WorldPose(const mjData* d) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(d->xmat + 9 * body);
  Pose pose;
  pose.pos = Eigen::Vector3d(d->xpos + 3 * body) + xmat * pos;
  pose.rot = xmat * rot;
  return pose;
}

std::string TcpCandidates(const mjModel* m) {
  return "sites are: " + JoinNames(Names(m, mjOBJ_SITE, 0, m->nsite)) +
         "; bodies are: " + JoinNames(Names(m, mjOBJ_BODY, 1, m->nbody));
}

std::optional<Tcp> ResolveTcp(const mjModel* m, const std::string& spec) {
  Tcp tcp;
  tcp.name = spec;
  // A site's name is taken whole, so that a site may have ':' in its name.
  const int site = mj_name2id(m, mjOBJ_SITE, spec.c_str());
  if (site >= 0) {
    tcp.site = site;
    tcp.body = m->site_bodyid[site];
    tcp.pos = Eigen::Vector3d(m->site_pos + 3 * site);
    mjtNum mat[9];
    mju_quat2Mat(mat, m->site_quat + 4 * site);
    tcp.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
    return tcp;
  }
  const std::size_t colon = spec.find(':');
  const std::string body_name = spec.substr(0, colon);
  if (colon != std::string::npos) {
    tcp.pos =
        ParsePoint(spec.substr(colon + 1), "TCP '" + spec +
                                               "': the offset after ':' (X,Y,Z in metres, in the "
                                               "body's frame)");
  }
  tcp.body = body_name.empty() ? -1 : mj_name2id(m, mjOBJ_BODY, body_name.c_str());
  if (tcp.body < 0) {
    if (colon == std::string::npos) return std::nullopt;
    throw InputError("TCP '" + spec + "': no body named '" + body_name + "'; " + TcpCandidates(m));
  }
  return tcp;
}

}  // namespace urplan
