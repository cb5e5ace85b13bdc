// Scene: a compiled MuJoCo model and what urplan knows about it: which six hinge joints are the
// arm, their limits, the TCP, and which geoms belong to the arm, its base or the environment.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/core/geom_distance.h"
#include "src/core/pose.h"
#include "src/core/types.h"
#include "src/model/arm_kinematics.h"
#include "src/model/model_cache.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/tcp.h"

namespace urplan {

struct SceneOptions {
  // The arm's joints, base to tip. Empty: auto-detect the one chain of six hinges.
  std::vector<std::string> joint_names;
  // The tool centre point: a site's name, or a body's name with an optional offset in its frame,
  // "BODY:X,Y,Z" (metres; src/model/tcp.h). When a plain name matches nothing the scene has no TCP.
  std::string tcp = "tcp";
  // Body pairs urplan does not check although MuJoCo collides them (names, either order): for
  // models that cannot say <contact><exclude> (URDF), e.g. a base and shoulder that overlap at
  // the joint. Each is recorded in the scene (Scene::user_excluded) and in what it certifies.
  std::vector<std::pair<std::string, std::string>> exclude;
  // Or a joint group of the model (an SRDF's <group>, written by scene new --srdf as the custom
  // text "group:NAME"), used when joint_names is empty. A group the model lacks is an InputError
  // when `group_required`, else the arm is auto-detected (a MoveIt request's group_name).
  std::string group;
  bool group_required = true;
};

// The custom texts that name joint groups: "group:NAME" with the joints' names, base to tip,
// separated by spaces.
inline constexpr char kGroupTextPrefix[] = "group:";
// The model's joint groups; the joints of one (empty when the model has no such group).
std::vector<std::string> ModelGroups(const mjModel* m);
std::vector<std::string> GroupJoints(const mjModel* m, const std::string& group);

// "BODY:BODY" as --exclude and a problem's "exclude" take it; throws InputError naming `what`.
std::pair<std::string, std::string> ParseBodyPair(const std::string& text, const std::string& what);

// Where a geom sits relative to the arm.
enum class GeomRole {
  kArm,          // on a body moved by the arm's joints
  kBase,         // on the robot's fixed base (the body that carries the first joint, and its rest)
  kEnvironment,  // everything else
};

// A geom moved by a task (src/app/task.h): from a step on, fixed to `body` at `local` (its pose in
// the body's frame) instead of where the model puts it. `attached`: carried by the arm (`body` is
// the TCP's), and then checked against every arm, base and environment geom whose
// contype/conaffinity it meets, except the geoms of `exempt_bodies` (the links that hold it) and
// the other geoms of the same object (`object`). Not attached: a static geom of `body` (the world
// when released, its own body before it is picked up), paired by MuJoCo's rules as any other
// except with `exempt_bodies` (the gripper, on the moves just before a grasp and after a release).
//
// Pairs are judged by MuJoCo's rules as if the object were a body of its own, `object`, welded
// to `body` (src/model/collision_rules.h): explicit <pair>s always, never two geoms of the same
// object, <exclude>s of the object's original bodies, never geoms of one rigid group (a carried
// part and the links welded to the TCP's body keep their distance), contype/conaffinity. The
// parent filter is not applied to placed geoms (a carried part is checked against the link
// above the TCP's, which MuJoCo would skip for a child body).
//
// The exemption of `exempt_bodies` is a bound when `grasp_bounded`: each pair of this geom with a
// geom of those bodies that the rules collide is kept at least `grasp_least` of that geom (the
// distance measured at the grasp, src/certify/task_certifier.h), or the padding when less; a
// pair without an entry is not collided by the rules. Without `grasp_bounded` the exemption is
// a blank, for planning only (the certificate always bounds it).
struct GeomPlacement {
  int geom = -1;
  int body = 0;
  Pose local;
  bool attached = false;
  std::string object;
  std::vector<int> exempt_bodies;
  bool grasp_bounded = false;
  std::vector<std::pair<int, double>> grasp_least;  // (geom of an exempt body, metres >= 0)
};

// A pair of geoms whose distance depends on the arm's configuration, ready for MuJoCo's
// narrow-phase function. geom1's type is <= geom2's, as mjCOLLISIONFUNC expects.
struct GeomPair {
  int geom1 = -1;
  int geom2 = -1;
  mjfCollision collide = nullptr;
  double rbound = 0.0;  // sum of bounding-sphere radii; 0 when either geom is unbounded (plane)
  bool self = false;    // robot vs robot (arm-arm or arm-base), otherwise arm vs environment
  // How fast the pair's distance can change: for a joint-space move dq, no point of one geom moves
  // relative to the other by more than sum_i motion_weight[i] * |dq_i| (metres). Joints that move
  // both geoms rigidly together weigh 0.
  JointVector motion_weight = JointVector::Zero();
  // The least distance this pair must keep when it is below the checker's padding (a bounded
  // grasp, GeomPlacement::grasp_least): the checker counts the pair's distance as that much
  // further, so that every certificate asks it to keep `least` instead of the padding.
  // Infinite: the padding, as for every other pair.
  double least = std::numeric_limits<double>::infinity();
};

// A joint value outside its range.
struct LimitViolation {
  int joint = -1;  // index 0..5 in the arm
  double value = 0.0;
};

// Whether `body` is `root` or below it in m's kinematic tree (every body is below the world, 0).
bool IsInSubtree(const mjModel* m, int body, int root);

// The most geoms a model may have (every check considers each arm geom against all of them).
inline constexpr int kMaxGeoms = 50000;

class Scene {
 public:
  // Loads and compiles an MJCF file (includes resolve relative to it). Throws InputError naming
  // the file and what is wrong.
  static std::shared_ptr<const Scene> Load(const std::string& path,
                                           const SceneOptions& options = {});
  // The scene with some geoms moved (attached to the arm or released elsewhere): a copy of the
  // compiled model with those geoms re-homed, analysed as Load does (pairs, reaches, overlaps).
  // `placements` replaces the base's own (a geom not named goes back where the model has it).
  // Throws InputError for a geom or body id out of range.
  static std::shared_ptr<const Scene> Derive(const Scene& base,
                                             std::vector<GeomPlacement> placements);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // The model as loaded (for simulation and rendering).
  const mjModel* model() const { return model_.get(); }
  // The same model with a small mjData (small stack, no contact or constraint buffers), for
  // kinematics and collision queries, which use none of them: an mjData of the loaded model is
  // megabytes, all written when it is made.
  const mjModel* query_model() const { return query_model_.get(); }
  const std::string& path() const { return path_; }
  // The files the model was compiled from and their SHA-256 (src/model/model_cache.h): what
  // every certificate of this scene is bound to.
  const ModelIdentity& identity() const { return identity_; }

  const std::array<int, kArmJoints>& joint_ids() const { return joint_ids_; }
  const std::array<int, kArmJoints>& qpos_addresses() const { return qpos_addresses_; }
  const std::array<std::string, kArmJoints>& joint_names() const { return joint_names_; }
  // Joint ranges in radians; unlimited hinges get [-2 pi, 2 pi].
  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }

  bool WithinLimits(const JointVector& q) const;
  // The joints outside their range (NaN counts as outside).
  std::vector<LimitViolation> LimitViolations(const JointVector& q) const;
  // "elbow_joint = 200° is outside [-180°, 180°]" (degrees) or the same in radians.
  std::string DescribeViolation(const LimitViolation& v, bool degrees) const;
  // True when `q`, given in radians, leaves the joint limits but read as degrees would be within
  // them, with some value past 2 pi in magnitude: a pendant's degrees passed without --deg.
  bool LooksLikeDegrees(const JointVector& q) const;
  // Throws InputError "<what>: <every violation described>" when q is outside the limits.
  void RequireWithinLimits(const JointVector& q, const std::string& what, bool degrees) const;

  // A named configuration: the arm's values in the model's <key> of that name (an SRDF's
  // group_state, written by scene new --srdf); nullopt when there is none. ConfigurationNames
  // lists the named keys.
  std::optional<JointVector> NamedConfiguration(const std::string& name) const;
  std::vector<std::string> ConfigurationNames() const;

  // Writes q into qpos (other joints keep their values).
  void SetArmQpos(const JointVector& q, mjtNum* qpos) const;

  // Kinematics of the arm's moving bodies only (see ArmKinematics::supported()).
  const ArmKinematics& arm_kinematics() const { return *arm_kinematics_; }

  // The TCP; throws InputError listing the model's sites and bodies when there is none.
  const Tcp& tcp() const;
  bool has_tcp() const { return tcp_.has_value(); }
  // The TCP as named (SceneOptions::tcp), for messages and JSON.
  const std::string& tcp_name() const { return tcp_name_; }
  // The TCP's world pose from d's xpos and xmat (mj_kinematics, or a checker's data).
  Pose TcpPose(const mjData* d) const { return tcp().WorldPose(d); }
  // The arm's base frame: the body that carries the arm (the parent of the body the first arm
  // joint moves; the world when the arm hangs from it), where the controller's poses live.
  int base_body() const { return base_body_; }
  // Its world pose (the body's frame at the model's reference configuration qpos0).
  const Pose& base_pose() const { return base_pose_; }
  // A site by name; throws InputError listing the model's sites.
  int FindSite(const std::string& name) const;

  GeomRole geom_role(int geom) const { return geom_roles_[geom]; }
  // The shape urplan measures distances to (src/core/geom_distance.h), for every geom.
  const GeomShape& geom_shape(int geom) const { return geom_shapes_[geom]; }
  // The geom's name, or "<body>/geom<k>" (k-th geom of its body) when it has none.
  std::string GeomName(int geom) const;
  std::string BodyName(int body) const;

  // For each geom and arm joint i: an upper bound on the distance of any point of the geom from
  // joint i's axis, in any configuration (0 when joint i does not move the geom).
  const JointVector& geom_reach(int geom) const { return geom_reach_[geom]; }
  // The same bound for the TCP's point: how far it can move per radian of joint i (zero without
  // a TCP).
  const JointVector& tcp_reach() const { return tcp_reach_; }

  // The geom pairs a validity check must look at: every pair with a geom on the arm that
  // MuJoCo 2.2.2's mj_collision tests (src/model/collision_rules.h: explicit <pair>s, welds, the
  // parent filter as <option><flag filterparent> sets it, <exclude>, contype/conaffinity), less
  // the user's SceneOptions::exclude. Pairs whose distance no arm motion changes (base vs
  // environment) are left out. Every user of pairs (checker, certifiers, blends, the start box,
  // the potential field) takes this list.
  const std::vector<GeomPair>& collision_pairs() const { return pairs_; }
  // The body pairs of SceneOptions::exclude, as "A:B" with the model's names, in the order given.
  const std::vector<std::string>& user_excluded() const { return user_excluded_names_; }
  // The geoms moved by Derive (empty for a scene as loaded).
  const std::vector<GeomPlacement>& placements() const { return placements_; }
  // The placement of `geom`, or null when it is where the model has it.
  const GeomPlacement* placement(int geom) const;
  const SceneOptions& options() const { return options_; }
  // The body the model puts `geom` on (before any placement).
  int original_body(int geom) const { return original_body_[geom]; }

  // Configurations sampled at load for body pairs in contact in all of them (refused).
  static constexpr int kOverlapSamples = 32;

 private:
  Scene() = default;
  // Everything Load does after compiling: the arm, TCP, roles, reaches, pairs, overlap check.
  static void Analyse(Scene* scene, const SceneOptions& options);
  void FindArm(const SceneOptions& options);
  void ClassifyGeoms();
  void BuildPairs(const SceneOptions& options);
  // Refuses arm joints that are not hinges or slides below the arm's first joint (ball, free).
  void CheckArmJoints() const;
  // Refuses a body pair of the arm that is in contact at every sampled configuration.
  void CheckPermanentOverlaps() const;
  // Both read the model placed at qpos0 (mj_kinematics).
  void ComputeMotionWeights(const mjData* d);
  void FindBase(const mjData* d);
  std::string SiteList() const;

  ModelPtr model_;
  ModelPtr query_model_;
  SceneOptions options_;
  std::vector<GeomPlacement> placements_;
  // Every geom's body, pos, quat and sameframe as compiled, for Derive.
  std::vector<int> original_body_;
  std::vector<mjtNum> original_pos_, original_quat_;
  std::vector<mjtByte> original_sameframe_;
  std::string path_;
  ModelIdentity identity_;
  std::array<int, kArmJoints> joint_ids_{};
  std::array<int, kArmJoints> qpos_addresses_{};
  std::array<std::string, kArmJoints> joint_names_;
  JointVector lower_ = JointVector::Zero();
  JointVector upper_ = JointVector::Zero();
  std::optional<Tcp> tcp_;
  int base_body_ = 0;
  Pose base_pose_;
  std::string tcp_name_;
  std::vector<GeomRole> geom_roles_;
  std::vector<GeomShape> geom_shapes_;
  std::vector<GeomPair> pairs_;
  std::vector<std::string> user_excluded_names_;
  std::vector<JointVector> geom_reach_;
  JointVector tcp_reach_ = JointVector::Zero();
  std::unique_ptr<ArmKinematics> arm_kinematics_;
};

}  // namespace urplan
