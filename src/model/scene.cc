#include "src/model/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <utility>

#include "src/model/collision_rules.h"
#include "src/model/model_cache.h"
#include "src/model/mujoco_handlers.h"

namespace urplan {
namespace {

constexpr double kUnlimitedRange = 2.0 * kPi;
// mjtNums of mjData stack for queries (512 kB); mj_kinematics and the narrow phase use little.
constexpr int kQueryStack = 1 << 16;

std::string FormatNumber(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

// The hinge joint nearest above joint j in the kinematic tree, or -1.
int HingeParent(const mjModel* m, int j) {
  const int body = m->jnt_bodyid[j];
  for (int k = j - 1; k >= m->body_jntadr[body]; --k) {
    if (m->jnt_type[k] == mjJNT_HINGE) return k;
  }
  for (int b = m->body_parentid[body]; b > 0; b = m->body_parentid[b]) {
    for (int k = m->body_jntadr[b] + m->body_jntnum[b] - 1; k >= m->body_jntadr[b]; --k) {
      if (m->jnt_type[k] == mjJNT_HINGE) return k;
    }
  }
  return -1;
}

std::string JointName(const mjModel* m, int j) {
  const char* name = mj_id2name(m, mjOBJ_JOINT, j);
  return name ? name : "joint" + std::to_string(j);
}

}  // namespace

bool IsInSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == root) return true;
  }
  return root == 0;
}

std::shared_ptr<const Scene> Scene::Load(const std::string& path, const SceneOptions& options) {
  InstallMujocoHandlers();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MissingFileError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");

  // MuJoCo's XML compiler, or the compiled model from the cache (src/model/model_cache.h).
  std::string error;
  ModelIdentity identity;
  ModelPtr loaded = LoadModelCached(path, &error, nullptr, &identity);
  if (!loaded) {
    std::string text = error;
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    throw InputError(path + ": MuJoCo cannot load it: " + (text.empty() ? "unknown error" : text));
  }
  std::shared_ptr<Scene> scene(new Scene());
  scene->model_ = std::move(loaded);
  const mjModel* model = scene->model_.get();
  if (const std::string flag = CollisionRules::ContactsDisabled(model); !flag.empty()) {
    throw InputError(path + ": " + flag +
                     " turns MuJoCo's collision detection off in this model, so nothing could be "
                     "checked against it; remove the flag (urplan judges contacts as MuJoCo does)");
  }
  if (model->ngeom > kMaxGeoms) {
    throw InputError(path + ": " + std::to_string(model->ngeom) + " geoms, more than the " +
                     std::to_string(kMaxGeoms) + " urplan takes in one model");
  }
  // The query model is the model with smaller stacks: a view, not a copy (the model's textures
  // alone are megabytes, and every array is read only).
  scene->query_model_ = ViewOfModel(model);
  // Queries use neither MuJoCo's contact list nor its constraint arrays (njmax^2 doubles).
  scene->query_model_->nstack = std::min(model->nstack, kQueryStack);
  scene->query_model_->nconmax = 1;
  scene->query_model_->njmax = 1;
  scene->path_ = path;
  scene->identity_ = std::move(identity);
  scene->original_body_.assign(model->geom_bodyid, model->geom_bodyid + model->ngeom);
  scene->original_pos_.assign(model->geom_pos, model->geom_pos + 3 * model->ngeom);
  scene->original_quat_.assign(model->geom_quat, model->geom_quat + 4 * model->ngeom);
  scene->original_sameframe_.assign(model->geom_sameframe, model->geom_sameframe + model->ngeom);
  Analyse(scene.get(), options);
  return scene;
}

void Scene::Analyse(Scene* scene, const SceneOptions& options) {
  const std::string& path = scene->path_;
  const mjModel* model = scene->model_.get();
  scene->options_ = options;
  try {
    scene->FindArm(options);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  scene->tcp_name_ = options.tcp;
  try {
    scene->tcp_ = ResolveTcp(model, options.tcp);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  scene->ClassifyGeoms();
  {
    // The model at qpos0, placed once for the motion weights and the base frame.
    const DataPtr data = MakeData(scene->query_model_.get());
    mj_kinematics(scene->query_model_.get(), data.get());
    scene->ComputeMotionWeights(data.get());
    scene->FindBase(data.get());
  }
  scene->arm_kinematics_ = std::make_unique<ArmKinematics>(scene->query_model_.get(),
                                                           model->jnt_bodyid[scene->joint_ids_[0]]);
  scene->CheckArmJoints();
  scene->BuildPairs(options);
  scene->CheckPermanentOverlaps();
}

std::shared_ptr<const Scene> Scene::Derive(const Scene& base,
                                           std::vector<GeomPlacement> placements) {
  std::shared_ptr<Scene> scene(new Scene());
  scene->model_ = CopyModel(base.model_.get());
  // A view of the new model's arrays, with the base's query sizes.
  scene->query_model_ = ViewOfModel(scene->model_.get());
  scene->query_model_->nstack = base.query_model_->nstack;
  scene->query_model_->nconmax = base.query_model_->nconmax;
  scene->query_model_->njmax = base.query_model_->njmax;
  scene->path_ = base.path_;
  scene->identity_ = base.identity_;
  {
    mjModel* m = scene->model_.get();  // its arrays are the query model's too
    // Every geom back where the model has it, then the placements.
    for (const GeomPlacement& p : base.placements_) {
      const int g = p.geom;
      m->geom_bodyid[g] = base.original_body(g);
      mju_copy3(m->geom_pos + 3 * g, base.original_pos_.data() + 3 * g);
      mju_copy4(m->geom_quat + 4 * g, base.original_quat_.data() + 4 * g);
      m->geom_sameframe[g] = base.original_sameframe_[g];
    }
    for (const GeomPlacement& p : placements) {
      if (p.geom < 0 || p.geom >= m->ngeom || p.body < 0 || p.body >= m->nbody) {
        throw InputError(base.path_ + ": a placement names geom " + std::to_string(p.geom) +
                         " or body " + std::to_string(p.body) + ", out of range");
      }
      m->geom_bodyid[p.geom] = p.body;
      mju_copy3(m->geom_pos + 3 * p.geom, p.local.pos.data());
      mjtNum mat[9];
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) mat[3 * r + c] = p.local.rot(r, c);
      }
      mju_mat2Quat(m->geom_quat + 4 * p.geom, mat);
      m->geom_sameframe[p.geom] = 0;
    }
  }
  scene->original_body_ = base.original_body_;
  scene->original_pos_ = base.original_pos_;
  scene->original_quat_ = base.original_quat_;
  scene->original_sameframe_ = base.original_sameframe_;
  scene->placements_ = std::move(placements);
  Analyse(scene.get(), base.options_);
  return scene;
}

const GeomPlacement* Scene::placement(int geom) const {
  for (const GeomPlacement& p : placements_) {
    if (p.geom == geom) return &p;
  }
  return nullptr;
}

std::vector<std::string> ModelGroups(const mjModel* m) {
  std::vector<std::string> out;
  for (int t = 0; t < m->ntext; ++t) {
    const std::string name = m->names + m->name_textadr[t];
    if (name.rfind(kGroupTextPrefix, 0) == 0)
      out.push_back(name.substr(sizeof kGroupTextPrefix - 1));
  }
  return out;
}

std::vector<std::string> GroupJoints(const mjModel* m, const std::string& group) {
  const int t = mj_name2id(m, mjOBJ_TEXT, (kGroupTextPrefix + group).c_str());
  std::vector<std::string> out;
  if (t < 0) return out;
  std::istringstream words(std::string(m->text_data + m->text_adr[t]));
  for (std::string w; words >> w;) out.push_back(w);
  return out;
}

std::optional<JointVector> Scene::NamedConfiguration(const std::string& name) const {
  const mjModel* m = model_.get();
  const int k = mj_name2id(m, mjOBJ_KEY, name.c_str());
  if (k < 0) return std::nullopt;
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) q[i] = m->key_qpos[k * m->nq + qpos_addresses_[i]];
  return q;
}

std::vector<std::string> Scene::ConfigurationNames() const {
  const mjModel* m = model_.get();
  std::vector<std::string> out;
  for (int k = 0; k < m->nkey; ++k) {
    const char* name = m->names + m->name_keyadr[k];
    if (*name) out.push_back(name);
  }
  return out;
}

void Scene::FindBase(const mjData* d) {
  const mjModel* m = query_model_.get();
  base_body_ = m->body_parentid[m->jnt_bodyid[joint_ids_[0]]];
  for (int r = 0; r < 3; ++r) {
    base_pose_.pos[r] = d->xpos[3 * base_body_ + r];
    for (int c = 0; c < 3; ++c) base_pose_.rot(r, c) = d->xmat[9 * base_body_ + 3 * r + c];
  }
}

void Scene::FindArm(const SceneOptions& options) {
  const mjModel* m = model_.get();
  std::vector<int> hinges;
  std::vector<std::string> hinge_names;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_HINGE) {
      hinges.push_back(j);
      hinge_names.push_back(JointName(m, j));
    }
  }

  std::vector<std::string> names = options.joint_names;
  if (names.empty() && !options.group.empty()) {
    names = GroupJoints(m, options.group);
    if (names.empty() && options.group_required) {
      const std::vector<std::string> groups = ModelGroups(m);
      throw InputError("the model has no joint group '" + options.group + "' (" +
                       (groups.empty() ? std::string("it has none: an SRDF's groups come in with "
                                                     "scene new --robot URDF --srdf SRDF")
                                       : "its groups: " + JoinNames(groups)) +
                       ")");
    }
    if (!names.empty() && names.size() != kArmJoints) {
      throw InputError("the joint group '" + options.group + "' has " +
                       std::to_string(names.size()) + " joints (" + JoinNames(names) +
                       "); the arm is 6 hinges, base to tip");
    }
  }
  std::vector<int> chain;
  if (!names.empty()) {
    if (names.size() != kArmJoints) {
      throw InputError(std::to_string(names.size()) + " arm joints named; expected 6, base to tip");
    }
    for (const auto& name : names) {
      const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      if (j < 0) {
        throw InputError("no joint named '" + name +
                         "'; hinge joints are: " + JoinNames(hinge_names));
      }
      if (m->jnt_type[j] != mjJNT_HINGE) throw InputError("joint '" + name + "' is not a hinge");
      if (!chain.empty()) {
        const int prev = chain.back();
        const bool below = m->jnt_bodyid[j] == m->jnt_bodyid[prev]
                               ? j > prev
                               : IsInSubtree(m, m->jnt_bodyid[j], m->jnt_bodyid[prev]);
        if (!below) {
          throw InputError("joint '" + name + "' does not come after '" + JointName(m, prev) +
                           "' in the kinematic chain; name the arm's joints base to tip");
        }
      }
      chain.push_back(j);
    }
  } else {
    // Each hinge whose chain of single hinge children is six long is a candidate arm.
    std::vector<int> parent(m->njnt, -1);
    std::vector<std::vector<int>> children(m->njnt);
    for (int j : hinges) {
      parent[j] = HingeParent(m, j);
      if (parent[j] >= 0) children[parent[j]].push_back(j);
    }
    std::vector<std::vector<int>> candidates;
    for (int root : hinges) {
      if (parent[root] >= 0) continue;
      std::vector<int> path = {root};
      while (path.size() < kArmJoints && children[path.back()].size() == 1) {
        path.push_back(children[path.back()][0]);
      }
      if (path.size() == kArmJoints) candidates.push_back(path);
    }
    if (candidates.size() != 1) {
      throw InputError("cannot find the arm: " +
                       std::string(candidates.empty() ? "no" : std::to_string(candidates.size())) +
                       " unbranched chain(s) of 6 hinge joints among the model's " +
                       std::to_string(hinges.size()) + " hinges (" + JoinNames(hinge_names) +
                       "); name the arm's joints explicitly, base to tip");
    }
    chain = candidates[0];
  }

  for (int i = 0; i < kArmJoints; ++i) {
    const int j = chain[i];
    joint_ids_[i] = j;
    qpos_addresses_[i] = m->jnt_qposadr[j];
    joint_names_[i] = JointName(m, j);
    if (m->jnt_limited[j]) {
      lower_[i] = m->jnt_range[2 * j];
      upper_[i] = m->jnt_range[2 * j + 1];
    } else {
      lower_[i] = -kUnlimitedRange;
      upper_[i] = kUnlimitedRange;
    }
  }
}

void Scene::ClassifyGeoms() {
  const mjModel* m = model_.get();
  const int arm_root = m->jnt_bodyid[joint_ids_[0]];
  // The robot's fixed base is the body that carries the arm, unless that is the world itself.
  const int base_root = m->body_parentid[arm_root];
  geom_roles_.assign(m->ngeom, GeomRole::kEnvironment);
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (IsInSubtree(m, body, arm_root)) {
      geom_roles_[g] = GeomRole::kArm;
    } else if (base_root > 0 && IsInSubtree(m, body, base_root)) {
      geom_roles_[g] = GeomRole::kBase;
    }
  }
}

void Scene::ComputeMotionWeights(const mjData* d) {
  // Distances between consecutive joint anchors, and from each geom to the anchor of the last arm
  // joint that moves it, are the same in every configuration; chaining them bounds the reach.
  const mjModel* m = query_model_.get();
  auto anchor = [&](int i) {
    return Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * joint_ids_[i]);
  };
  // The reach of a point of `body` at distance `extent` around `centre` (world, at qpos0).
  auto reach_of = [&](int body, const Eigen::Vector3d& centre, double extent) {
    JointVector out = JointVector::Zero();
    int last = -1;  // the deepest arm joint above the body
    for (int i = 0; i < kArmJoints; ++i) {
      if (IsInSubtree(m, body, m->jnt_bodyid[joint_ids_[i]])) last = i;
    }
    if (last < 0) return out;
    double reach = (centre - anchor(last)).norm() + extent;
    for (int i = last; i >= 0; --i) {
      out[i] = reach;
      if (i > 0) reach += (anchor(i) - anchor(i - 1)).norm();
    }
    return out;
  };
  geom_reach_.assign(m->ngeom, JointVector::Zero());
  for (int g = 0; g < m->ngeom; ++g) {
    if (geom_roles_[g] != GeomRole::kArm) continue;
    geom_reach_[g] =
        reach_of(m->geom_bodyid[g], Eigen::Vector3d(d->geom_xpos + 3 * g), m->geom_rbound[g]);
  }
  if (tcp_) tcp_reach_ = reach_of(tcp_->body, tcp_->WorldPoint(d), 0.0);
}

void Scene::BuildPairs(const SceneOptions& options) {
  const mjModel* m = model_.get();
  const CollisionRules rules(m);
  // The user's exclusions, by body.
  std::set<std::pair<int, int>> user_excluded;
  user_excluded_names_.clear();
  for (const auto& [name1, name2] : options.exclude) {
    int ids[2];
    const std::string names[2] = {name1, name2};
    for (int k = 0; k < 2; ++k) {
      ids[k] = mj_name2id(m, mjOBJ_BODY, names[k].c_str());
      if (ids[k] < 0) {
        std::vector<std::string> bodies;
        for (int b = 1; b < m->nbody; ++b) bodies.push_back(BodyName(b));
        throw InputError(path_ + ": exclude " + name1 + ":" + name2 + ": no body named '" +
                         names[k] + "'; bodies are: " + JoinNames(bodies));
      }
    }
    if (ids[0] == ids[1]) {
      throw InputError(path_ + ": exclude " + name1 + ":" + name2 +
                       ": a body with itself (name two bodies)");
    }
    user_excluded.insert({std::min(ids[0], ids[1]), std::max(ids[0], ids[1])});
    user_excluded_names_.push_back(name1 + ":" + name2);
  }

  geom_shapes_.clear();
  for (int g = 0; g < m->ngeom; ++g) geom_shapes_.push_back(ShapeOf(m, g));
  auto add = [&](int g1, int g2) -> bool {
    if (m->geom_type[g1] > m->geom_type[g2]) std::swap(g1, g2);
    mjfCollision collide = mjCOLLISIONFUNC[m->geom_type[g1]][m->geom_type[g2]];
    if (!collide) return false;  // MuJoCo has no test for these two types (e.g. plane-plane)
    for (int g : {g1, g2}) {
      if (geom_shapes_[g].core == CoreKind::kNone) {
        const int other = g == g1 ? g2 : g1;
        throw InputError(path_ + ": geom '" + GeomName(g) + "' (" + GeomTypeName(m->geom_type[g]) +
                         ") can touch the arm's geom '" + GeomName(other) +
                         "', and urplan has no sound distance for that type; supported: "
                         "plane, hfield, sphere, capsule, ellipsoid, cylinder, box, mesh (set "
                         "its contype/conaffinity to 0 or exclude the bodies)");
      }
    }
    GeomPair pair;
    pair.geom1 = g1;
    pair.geom2 = g2;
    pair.collide = collide;
    const double r1 = m->geom_rbound[g1], r2 = m->geom_rbound[g2];
    pair.rbound = (r1 > 0 && r2 > 0) ? r1 + r2 : 0.0;
    pair.self =
        geom_roles_[g1] != GeomRole::kEnvironment && geom_roles_[g2] != GeomRole::kEnvironment;
    for (int i = 0; i < kArmJoints; ++i) {
      const double reach1 = geom_reach_[g1][i], reach2 = geom_reach_[g2][i];
      // A joint that moves both geoms moves them together; only the others change the distance.
      pair.motion_weight[i] = (reach1 > 0) == (reach2 > 0) ? 0.0 : reach1 + reach2;
    }
    pairs_.push_back(pair);
    return true;
  };

  // Placed geoms (a task's parts: carried, released, or at home by a grasp) are judged as bodies
  // of their own where they are now (GeomPlacement), with the <exclude>s of their bodies in the
  // model.
  std::vector<const GeomPlacement*> placed(m->ngeom, nullptr);
  for (const GeomPlacement& p : placements_) placed[p.geom] = &p;
  auto exempt_of = [&](const GeomPlacement* p, int other) {
    if (!p) return false;
    return std::find(p->exempt_bodies.begin(), p->exempt_bodies.end(), m->geom_bodyid[other]) !=
           p->exempt_bodies.end();
  };

  pairs_.clear();
  for (int g1 = 0; g1 < m->ngeom; ++g1) {
    for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
      if (geom_roles_[g1] != GeomRole::kArm && geom_roles_[g2] != GeomRole::kArm) continue;
      const GeomPlacement *p1 = placed[g1], *p2 = placed[g2];
      const int b1 = original_body_[g1], b2 = original_body_[g2];
      if (user_excluded.count({std::min(b1, b2), std::max(b1, b2)})) continue;
      if (!p1 && !p2) {
        if (CollisionRules::Collides(rules.Judge(g1, g2))) add(g1, g2);
        continue;
      }
      if (p1 && p2 && p1->object == p2->object) continue;
      const int w1 = m->body_weldid[m->geom_bodyid[g1]], w2 = m->body_weldid[m->geom_bodyid[g2]];
      if (!CollisionRules::Collides(rules.JudgePlaced(g1, g2, b1, b2, w1, w2))) continue;
      // The gripper's links about a grasp: exempt, as far as the grasp bounds it.
      double least = std::numeric_limits<double>::infinity();
      bool skip = false;
      for (const auto& [p, other] : {std::pair{p1, g2}, std::pair{p2, g1}}) {
        if (!exempt_of(p, other)) continue;
        if (!p->grasp_bounded) {
          skip = true;
          continue;
        }
        bool found = false;
        for (const auto& [geom, value] : p->grasp_least) {
          if (geom == other) {
            least = std::min(least, value);
            found = true;
          }
        }
        if (!found) {
          throw InputError(path_ + ": the grasp of '" + p->object + "' has no bound for geom '" +
                           GeomName(other) + "' (internal: measure every pair at the grasp)");
        }
      }
      if (skip) continue;
      if (add(g1, g2) && std::isfinite(least)) pairs_.back().least = std::max(0.0, least);
    }
  }
}

void Scene::CheckArmJoints() const {
  const mjModel* m = model_.get();
  const int arm_root = m->jnt_bodyid[joint_ids_[0]];
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    if (type == mjJNT_HINGE || type == mjJNT_SLIDE) continue;
    if (!IsInSubtree(m, m->jnt_bodyid[j], arm_root)) continue;
    throw InputError(path_ + ": joint '" + JointName(m, j) + "' on body '" +
                     BodyName(m->jnt_bodyid[j]) + "' is a " +
                     (type == mjJNT_BALL ? "ball" : "free") + " joint inside the arm (below '" +
                     joint_names_[0] +
                     "'); urplan bounds the motion of hinge and slide joints only: make it a "
                     "hinge, or remove it to weld the body to its parent");
  }
}

void Scene::CheckPermanentOverlaps() const {
  const mjModel* m = query_model_.get();
  // The robot's own body pairs (arm-arm, arm-base), which an exclusion can take out; an obstacle
  // the arm touches everywhere is the scene's to fix, and every check reports it.
  std::map<std::pair<int, int>, std::vector<std::size_t>> by_bodies;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (!pairs_[p].self) continue;
    const int b1 = m->geom_bodyid[pairs_[p].geom1], b2 = m->geom_bodyid[pairs_[p].geom2];
    by_bodies[{std::min(b1, b2), std::max(b1, b2)}].push_back(p);
  }
  if (by_bodies.empty()) return;
  // Configurations: qpos0 (clamped into the limits) and uniform samples, from a fixed seed.
  std::mt19937_64 rng(20261218);
  const DataPtr data = MakeData(m);
  std::map<std::pair<int, int>, std::pair<int, int>> always;  // body pair -> a touching geom pair
  for (const auto& entry : by_bodies) always[entry.first] = {-1, -1};
  std::array<mjContact, mjMAXCONPAIR> contacts;
  for (int sample = 0; sample < kOverlapSamples && !always.empty(); ++sample) {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) {
      if (sample == 0) {
        q[i] = std::clamp(m->qpos0[qpos_addresses_[i]], lower_[i], upper_[i]);
      } else {
        q[i] = std::uniform_real_distribution<double>(lower_[i], upper_[i])(rng);
      }
    }
    mju_copy(data->qpos, m->qpos0, m->nq);
    SetArmQpos(q, data->qpos);
    mj_kinematics(m, data.get());
    for (auto it = always.begin(); it != always.end();) {
      bool touching = false;
      for (const std::size_t p : by_bodies[it->first]) {
        const GeomPair& pair = pairs_[p];
        if (pair.collide(m, data.get(), contacts.data(), pair.geom1, pair.geom2, 0) > 0) {
          touching = true;
          it->second = {pair.geom1, pair.geom2};
          break;
        }
      }
      it = touching ? std::next(it) : always.erase(it);
    }
  }
  if (always.empty()) return;
  const auto& [bodies, geoms] = *always.begin();
  const std::string b1 = BodyName(bodies.first), b2 = BodyName(bodies.second);
  throw InputError(path_ + ": bodies '" + b1 + "' and '" + b2 +
                   "' are in contact in every one of " + std::to_string(kOverlapSamples) +
                   " configurations sampled (geoms '" + GeomName(geoms.first) + "' and '" +
                   GeomName(geoms.second) +
                   "'), so no configuration would be valid: MuJoCo collides them (" +
                   (m->body_weldid[bodies.first] == 0 || m->body_weldid[bodies.second] == 0
                        ? "its parent filter does not apply to a body welded to the world"
                        : "they are not parent and child, or the parent filter is disabled") +
                   "); add <contact><exclude body1=\"" + b1 + "\" body2=\"" + b2 +
                   "\"/> to the model, or exclude the pair for urplan: --exclude " + b1 + ":" + b2 +
                   " (a problem's \"exclude\": [[\"" + b1 + "\", \"" + b2 + "\"]])");
}

std::pair<std::string, std::string> ParseBodyPair(const std::string& text,
                                                  const std::string& what) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size() ||
      text.find(':', colon + 1) != std::string::npos) {
    throw InputError(what + ": '" + text + "' is not BODY:BODY (two body names)");
  }
  return {text.substr(0, colon), text.substr(colon + 1)};
}

bool Scene::WithinLimits(const JointVector& q) const {
  for (int i = 0; i < kArmJoints; ++i) {
    if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) return false;
  }
  return true;
}

std::vector<LimitViolation> Scene::LimitViolations(const JointVector& q) const {
  std::vector<LimitViolation> out;
  for (int i = 0; i < kArmJoints; ++i) {
    if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) out.push_back({i, q[i]});
  }
  return out;
}

std::string Scene::DescribeViolation(const LimitViolation& v, bool degrees) const {
  auto f = [degrees](double x) {
    return degrees ? FormatNumber(RadToDeg(x)) + "°" : FormatNumber(x);
  };
  return joint_names_[v.joint] + " = " + f(v.value) + " is outside [" + f(lower_[v.joint]) + ", " +
         f(upper_[v.joint]) + "]" + (degrees ? "" : " rad");
}

bool Scene::LooksLikeDegrees(const JointVector& q) const {
  if (!q.allFinite() || q.cwiseAbs().maxCoeff() <= 2 * kPi || WithinLimits(q)) return false;
  return WithinLimits(q * (kPi / 180.0));
}

void Scene::SetArmQpos(const JointVector& q, mjtNum* qpos) const {
  for (int i = 0; i < kArmJoints; ++i) qpos[qpos_addresses_[i]] = q[i];
}

void Scene::RequireWithinLimits(const JointVector& q, const std::string& what, bool degrees) const {
  const auto violations = LimitViolations(q);
  if (violations.empty()) return;
  std::string message = what + ": ";
  for (std::size_t i = 0; i < violations.size(); ++i) {
    message += (i ? "; " : "") + DescribeViolation(violations[i], degrees);
  }
  if (!degrees && LooksLikeDegrees(q)) {
    message +=
        " (these look like degrees: as degrees they are within the limits; --deg, "
        "\"degrees\": true in a problem file, or deg=True in Python)";
  }
  throw InputError(message);
}

std::string Scene::SiteList() const {
  std::vector<std::string> names;
  for (int s = 0; s < model_->nsite; ++s) {
    const char* name = mj_id2name(model_.get(), mjOBJ_SITE, s);
    if (name) names.push_back(name);
  }
  return JoinNames(names);
}

const Tcp& Scene::tcp() const {
  if (!tcp_) {
    throw InputError(path_ + ": no site or body named '" + tcp_name_ + "' for the TCP; " +
                     TcpCandidates(model_.get()));
  }
  return *tcp_;
}

int Scene::FindSite(const std::string& name) const {
  const int id = mj_name2id(model_.get(), mjOBJ_SITE, name.c_str());
  if (id < 0) {
    throw InputError(path_ + ": no site named '" + name + "'; sites are: " + SiteList());
  }
  return id;
}

std::string Scene::BodyName(int body) const {
  const char* name = mj_id2name(model_.get(), mjOBJ_BODY, body);
  return name ? name : "body" + std::to_string(body);
}

std::string Scene::GeomName(int geom) const {
  const char* name = mj_id2name(model_.get(), mjOBJ_GEOM, geom);
  if (name) return name;
  const int body = original_body_.empty() ? model_->geom_bodyid[geom] : original_body_[geom];
  return BodyName(body) + "/geom" + std::to_string(geom - model_->body_geomadr[body]);
}

}  // namespace urplan
