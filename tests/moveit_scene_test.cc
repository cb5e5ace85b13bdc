// MoveIt planning scenes read completely (issue 36): meshes and planes, the allowed collision
// matrix, attached objects and MoveIt's .scene text, on the project's UR5 (mjcf/ur5.xml) with
// fixtures written from the message definitions (tests/data/moveit/) and scenes written here
// around where the arm is.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <random>

#include "src/app/moveit.h"
#include "src/collision/collision_checker.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kUr5 = SourcePath("mjcf/ur5.xml");
const std::string kBin = SourcePath("tests/data/moveit/box_with_lid_scene.yaml");

JointVector Home() {
  JointVector q;
  q << 0, -1.5707963267948966, 0, -1.5707963267948966, 0, 0;
  return q;
}

std::string N(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string P(const Eigen::Vector3d& p) {
  return "[" + N(p[0]) + ", " + N(p[1]) + ", " + N(p[2]) + "]";
}

std::string Pose(const Eigen::Vector3d& p) {
  return "{position: " + P(p) + ", orientation: [0, 0, 0, 1]}";
}

// A cube of half size h as a shape_msgs/Mesh (12 triangles).
std::string CubeMesh(double h) {
  std::string v;
  for (int i = 0; i < 8; ++i) {
    v += std::string(i ? ", " : "") +
         P(Eigen::Vector3d(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h));
  }
  const int t[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::string tri;
  for (int i = 0; i < 12; ++i) {
    tri += std::string(i ? ", " : "") + "{vertex_indices: [" + std::to_string(t[i][0]) + ", " +
           std::to_string(t[i][1]) + ", " + std::to_string(t[i][2]) + "]}";
  }
  return "{vertices: [" + v + "], triangles: [" + tri + "]}";
}

std::string Box(const std::string& id, const Eigen::Vector3d& at, double h) {
  return "    - {id: " + id +
         ", header: {frame_id: world}, primitives: [{type: box, dimensions: [" + N(2 * h) + ", " +
         N(2 * h) + ", " + N(2 * h) + "]}], primitive_poses: [" + Pose(at) + "]}\n";
}

// Body poses of a scene's model at q (the arm's joints; the others at qpos0).
struct Poser {
  explicit Poser(const Scene& s) : scene(s), data(MakeData(s.model())) {}
  Eigen::Isometry3d Body(const std::string& name, const JointVector& q) {
    const mjModel* m = scene.model();
    for (int i = 0; i < kArmJoints; ++i) {
      data->qpos[m->jnt_qposadr[scene.joint_ids()[i]]] = q[i];
    }
    mj_kinematics(m, data.get());
    const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
    EXPECT_GE(b, 0) << name;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(data->xpos + 3 * b);
    t.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->xmat + 9 * b);
    return t;
  }
  Eigen::Vector3d Geom(const std::string& name, const JointVector& q) {
    Body("world", q);
    const int g = mj_name2id(scene.model(), mjOBJ_GEOM, name.c_str());
    EXPECT_GE(g, 0) << name;
    return Eigen::Vector3d(data->geom_xpos + 3 * g);
  }
  const Scene& scene;
  DataPtr data;
};

struct Imported {
  testing::CliResult cli;
  std::string path;
  std::shared_ptr<const Scene> scene;
};

Imported Import(const testing::TempDir& dir, const std::string& input, const std::string& name,
                const std::string& robot = kUr5) {
  Imported r;
  r.path = (dir.path() / (name + ".xml")).string();
  r.cli = RunCli({"scene", "import-moveit", input, "--robot", robot, "--out", r.path});
  if (r.cli.exit_code == 0) r.scene = Scene::Load(r.path);
  return r;
}

std::vector<JointVector> RandomConfigurations(int n) {
  std::mt19937 rng(36);
  std::uniform_real_distribution<double> u(-3.14, 3.14);
  std::vector<JointVector> out;
  for (int i = 0; i < n; ++i) {
    JointVector q;
    for (int j = 0; j < kArmJoints; ++j) q[j] = u(rng);
    out.push_back(q);
  }
  return out;
}

TEST(MoveItSceneParts, TheFixturesMeshesAndPlanesAreReadWithTheirPoses) {
  const MoveItScene s = ReadMoveItScene(kBin);
  ASSERT_EQ(s.objects.size(), 5u);
  EXPECT_EQ(s.objects[0].obstacle.name, "bin_0");  // the lid
  EXPECT_EQ(s.objects[1].obstacle.name, "bin_1");  // the bin
  EXPECT_EQ(s.objects[1].kind, MoveItScene::Object::Kind::kMesh);
  EXPECT_EQ(s.objects[1].mesh.vertices.size(), 8u);
  EXPECT_EQ(s.objects[1].mesh.triangles.size(), 10u);
  EXPECT_NEAR((s.objects[1].pose.translation() - Eigen::Vector3d(0.5, 0.3, 0.1)).norm(), 0, 1e-15);
  // The floor, 2 z + 0.2 = 0: z = -0.1, normal up.
  EXPECT_EQ(s.objects[2].kind, MoveItScene::Object::Kind::kPlane);
  EXPECT_NEAR((s.objects[2].pose.translation() - Eigen::Vector3d(0, 0, -0.1)).norm(), 0, 1e-15);
  EXPECT_NEAR((s.objects[2].pose.linear().col(2) - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-15);

  testing::TempDir dir;
  const Imported r = Import(dir, kBin, "bin");
  ASSERT_EQ(r.cli.exit_code, 0) << r.cli.err;
  EXPECT_THAT(r.cli.err, HasSubstr("object 'bin': a mesh; MuJoCo collides its convex hull"));
  EXPECT_THAT(r.cli.err, HasSubstr("object 'floor': a plane; MuJoCo's plane is a half-space: "
                                   "free toward (0 0 1)"));
  // The wall's coefficients point away from the robot (y = -0.8, normal -y): turned round.
  EXPECT_THAT(r.cli.err, HasSubstr("object 'wall': a plane; MuJoCo's plane is a half-space: "
                                   "free toward (0 1 0), the side against its coefficients'"));
  const mjModel* m = r.scene->model();
  const int bin = mj_name2id(m, mjOBJ_GEOM, "bin_1"), wall = mj_name2id(m, mjOBJ_GEOM, "wall");
  ASSERT_GE(bin, 0);
  ASSERT_GE(wall, 0);
  EXPECT_EQ(m->geom_type[bin], mjGEOM_MESH);
  EXPECT_EQ(m->geom_type[wall], mjGEOM_PLANE);
  EXPECT_EQ(m->geom_type[mj_name2id(m, mjOBJ_GEOM, "post")], mjGEOM_CYLINDER);
  // The bin's vertices in the world: from z = 0 to 0.2, turned 30 degrees about z at (0.5, 0.3).
  DataPtr d = MakeData(m);
  mj_kinematics(m, d.get());
  const int mesh = m->geom_dataid[bin];
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) {
    const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + i);
    const Eigen::Vector3d local(v[0], v[1], v[2]);
    const Eigen::Vector3d w =
        Eigen::Vector3d(d->geom_xpos + 3 * bin) +
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * bin) *
            local;
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  const double r30 = 0.15 * (std::cos(M_PI / 6) + std::sin(M_PI / 6));
  EXPECT_NEAR((lo - Eigen::Vector3d(0.5 - r30, 0.3 - r30, 0)).norm(), 0, 1e-6);
  EXPECT_NEAR((hi - Eigen::Vector3d(0.5 + r30, 0.3 + r30, 0.2)).norm(), 0, 1e-6);
  // The wall's free side is +y: its geom's z axis.
  EXPECT_NEAR(d->geom_xmat[9 * wall + 5], 1.0, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * wall + 1], -0.8, 1e-12);
}

TEST(MoveItSceneParts, AMeshObstacleBlocksAsTheBoxItIsTheHullOf) {
  testing::TempDir dir;
  // A cube around the wrist where the arm is at home: as a mesh, and as a box primitive.
  const auto bare = Scene::Load(kUr5);
  Poser poser(*bare);
  const Eigen::Vector3d wrist = poser.Body("wrist_3_link", Home()).translation();
  const std::string head = "world:\n  collision_objects:\n";
  const std::string mesh_yaml = head + "    - {id: cube, header: {frame_id: world}, meshes: [" +
                                CubeMesh(0.12) + "], mesh_poses: [" + Pose(wrist) + "]}\n";
  const Imported mesh = Import(dir, dir.Write("mesh.yaml", mesh_yaml), "mesh");
  ASSERT_EQ(mesh.cli.exit_code, 0) << mesh.cli.err;
  const Imported box = Import(dir, dir.Write("box.yaml", head + Box("cube", wrist, 0.12)), "box");
  ASSERT_EQ(box.cli.exit_code, 0) << box.cli.err;
  EXPECT_EQ(mesh.scene->model()->geom_type[mj_name2id(mesh.scene->model(), mjOBJ_GEOM, "cube")],
            mjGEOM_MESH);
  CollisionChecker with_mesh(mesh.scene), with_box(box.scene), alone(bare);
  EXPECT_TRUE(alone.IsValid(Home()));
  EXPECT_FALSE(with_mesh.IsValid(Home()));
  int valid = 0, differ = 0;
  for (const JointVector& q : RandomConfigurations(300)) {
    const bool v = with_mesh.IsValid(q);
    valid += v;
    differ += v != with_box.IsValid(q);
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(valid, 0);
}

TEST(MoveItSceneParts, AMeshFileNamedAsAResource) {
  testing::TempDir dir;
  // A binary STL of a tetrahedron, beside the scene.
  std::string stl(80, ' ');
  auto put32 = [&](std::uint32_t v) { stl.append(reinterpret_cast<const char*>(&v), 4); };
  auto putf = [&](float v) { stl.append(reinterpret_cast<const char*>(&v), 4); };
  const float v[4][3] = {{0, 0, 0}, {0.2f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.2f}};
  const int t[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  put32(4);
  for (const auto& tri : t) {
    for (int k = 0; k < 3; ++k) putf(0);
    for (const int i : tri) {
      for (int k = 0; k < 3; ++k) putf(v[i][k]);
    }
    stl += std::string(2, '\0');
  }
  std::filesystem::create_directories(dir.path() / "meshes");
  dir.Write("meshes/tet.stl", stl);
  const std::string yaml = dir.Write(
      "res.yaml",
      "world:\n  collision_objects:\n    - id: tet\n      meshes: [{resource: meshes/tet.stl, "
      "scale: [2, 2, 2]}]\n      mesh_poses: [{position: [0.4, 0.4, 0.1], orientation: [0, 0, 0, "
      "1]}]\n");
  const Imported r = Import(dir, yaml, "res");
  ASSERT_EQ(r.cli.exit_code, 0) << r.cli.err;
  const mjModel* m = r.scene->model();
  const int g = mj_name2id(m, mjOBJ_GEOM, "tet");
  ASSERT_GE(g, 0);
  EXPECT_EQ(m->geom_type[g], mjGEOM_MESH);
  // Scaled by 2: the tetrahedron's edge is 0.4 m long.
  EXPECT_GT(m->geom_rbound[g], 0.35);  // unscaled, no vertex is 0.25 m from the centre
  const std::string missing =
      dir.Write("missing.yaml",
                "world:\n  collision_objects:\n    - id: tet\n      meshes: [{resource: "
                "package://nowhere/tet.stl}]\n      mesh_poses: [{position: [0.4, 0.4, 0.1]}]\n");
  const Imported bad = Import(dir, missing, "missing");
  EXPECT_EQ(bad.cli.exit_code, 2);
  EXPECT_THAT(bad.cli.err, HasSubstr("package://nowhere/tet.stl"));
}

TEST(MoveItSceneParts, APlaneIsAHalfSpaceWithTheRobotOnItsFreeSide) {
  testing::TempDir dir;
  const auto bare = Scene::Load(kUr5);
  const std::string head = "world:\n  collision_objects:\n";
  // z = -0.2 written both ways round: the normal up (z + 0.2 = 0) and down (-z - 0.2 = 0).
  auto plane = [&](const std::string& coef) {
    return head + "    - {id: floor, planes: [{coef: " + coef +
           "}], plane_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]}\n";
  };
  const Imported up = Import(dir, dir.Write("up.yaml", plane("[0, 0, 1, 0.2]")), "up");
  ASSERT_EQ(up.cli.exit_code, 0) << up.cli.err;
  const Imported down = Import(dir, dir.Write("down.yaml", plane("[0, 0, -1, -0.2]")), "down");
  ASSERT_EQ(down.cli.exit_code, 0) << down.cli.err;
  EXPECT_THAT(down.cli.err, HasSubstr("the other side is solid"));
  // The same as a box 10 m deep under z = -0.2.
  const Imported box =
      Import(dir,
             dir.Write("box.yaml", head +
                                       "    - {id: floor, primitives: [{type: box, dimensions: "
                                       "[40, 40, 20]}], primitive_poses: [" +
                                       Pose(Eigen::Vector3d(0, 0, -10.2)) + "]}\n"),
             "box");
  ASSERT_EQ(box.cli.exit_code, 0) << box.cli.err;
  CollisionChecker u(up.scene), d(down.scene), b(box.scene), alone(bare);
  EXPECT_TRUE(u.IsValid(Home()));
  JointVector low = Home();
  low[1] = 0.8;  // the upper arm turned down: the wrist below z = -0.2
  EXPECT_TRUE(alone.IsValid(low));
  EXPECT_FALSE(u.IsValid(low));
  EXPECT_FALSE(d.IsValid(low));
  int valid = 0, differ = 0;
  for (const JointVector& q : RandomConfigurations(300)) {
    const bool v = u.IsValid(q);
    valid += v;
    differ += (v != b.IsValid(q)) + (v != d.IsValid(q));
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(valid, 0);
}

// The bodies of the scene's checked pairs that involve geom `name`.
std::set<std::string> PairedBodies(const Scene& s, const std::string& name) {
  const mjModel* m = s.model();
  const int g = mj_name2id(m, mjOBJ_GEOM, name.c_str());
  EXPECT_GE(g, 0) << name;
  std::set<std::string> out;
  for (const GeomPair& p : s.collision_pairs()) {
    if (p.geom1 != g && p.geom2 != g) continue;
    out.insert(mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[p.geom1 == g ? p.geom2 : p.geom1]));
  }
  return out;
}

TEST(MoveItSceneParts, TheAllowedCollisionMatrixExcludesItsAllowedPairs) {
  testing::TempDir dir;
  const std::string objects = "world:\n  collision_objects:\n" +
                              Box("crate", Eigen::Vector3d(0.5, 0, 0.3), 0.05) +
                              Box("ghost", Eigen::Vector3d(-0.5, 0, 0.3), 0.05) +
                              Box("plain", Eigen::Vector3d(0, 0.5, 0.3), 0.05);
  const Imported before = Import(dir, dir.Write("before.yaml", objects), "before");
  ASSERT_EQ(before.cli.exit_code, 0) << before.cli.err;
  EXPECT_TRUE(PairedBodies(*before.scene, "crate").count("wrist_3_link"));
  EXPECT_TRUE(PairedBodies(*before.scene, "ghost").count("forearm_link"));
  // crate with wrist_3_link, and two links, allowed; ghost allowed with everything (a default
  // entry); a name the model lacks.
  const std::string acm =
      objects +
      "allowed_collision_matrix:\n"
      "  entry_names: [crate, wrist_3_link, upper_arm_link, wrist_2_link, finger_link]\n"
      "  entry_values:\n"
      "    - {enabled: [false, true, false, false, false]}\n"
      "    - {enabled: [true, false, false, false, false]}\n"
      "    - {enabled: [false, false, false, true, false]}\n"
      "    - {enabled: [false, false, true, false, false]}\n"
      "    - {enabled: [false, false, false, false, false]}\n"
      "  default_entry_names: [ghost]\n"
      "  default_entry_values: [true]\n";
  const Imported after = Import(dir, dir.Write("acm.yaml", acm), "acm");
  ASSERT_EQ(after.cli.exit_code, 0) << after.cli.err;
  EXPECT_THAT(after.cli.err, HasSubstr("nor an object, skipped: finger_link"));
  EXPECT_THAT(after.cli.err, HasSubstr("wrist_3_link:crate"));
  const std::set<std::string> crate = PairedBodies(*after.scene, "crate");
  EXPECT_FALSE(crate.count("wrist_3_link"));
  EXPECT_TRUE(crate.count("wrist_2_link"));
  EXPECT_TRUE(crate.count("tool0"));
  EXPECT_TRUE(PairedBodies(*after.scene, "ghost").empty());
  EXPECT_EQ(PairedBodies(*after.scene, "plain"), PairedBodies(*before.scene, "plain"));
  // Two links: no pair of their geoms is left.
  const std::set<std::string> upper = PairedBodies(*after.scene, "upper_arm_col");
  EXPECT_FALSE(upper.count("wrist_2_link"));
  EXPECT_TRUE(PairedBodies(*before.scene, "upper_arm_col").count("wrist_2_link"));
  // The obstacles in a pair are bodies of their own, named as the objects.
  const mjModel* m = after.scene->model();
  EXPECT_GE(mj_name2id(m, mjOBJ_BODY, "crate"), 0);
  EXPECT_LT(mj_name2id(m, mjOBJ_BODY, "plain"), 0);
  const std::string text = testing::ReadFile(after.path);
  EXPECT_THAT(text, HasSubstr("<!-- allowed_collision_matrix: wrist_3_link and crate -->"));
}

TEST(MoveItSceneParts, AnAttachedObjectMovesWithItsLinkAndCollides) {
  testing::TempDir dir;
  const auto bare = Scene::Load(kUr5);
  Poser poser(*bare);
  const Eigen::Vector3d offset(0, 0, 0.4);  // along the flange, beyond the tool (0.26 m)
  const Eigen::Vector3d held = poser.Body("wrist_3_link", Home()) * offset;
  const std::string obstacle =
      "world:\n  collision_objects:\n    - {id: ball, primitives: [{type: sphere, dimensions: "
      "[0.03]}], primitive_poses: [" +
      Pose(held) + "]}\n";
  const std::string state =
      "robot_state:\n  joint_state:\n    name: [shoulder_pan_joint, shoulder_lift_joint, "
      "elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]\n    position: [0, "
      "-1.5707963267948966, 0, -1.5707963267948966, 0, 0]\n";
  auto attached = [&](const std::string& frame, const Eigen::Vector3d& at) {
    return state +
           "  attached_collision_objects:\n    - link_name: wrist_3_link\n      touch_links: "
           "[tool0, wrist_3_link]\n      object:\n        id: part\n        header: {frame_id: " +
           frame +
           "}\n        primitives: [{type: box, dimensions: [0.06, 0.06, 0.06]}]\n        "
           "primitive_poses: [" +
           Pose(at) + "]\n";
  };
  const Imported alone = Import(dir, dir.Write("alone.yaml", obstacle), "alone");
  ASSERT_EQ(alone.cli.exit_code, 0) << alone.cli.err;
  const Imported in_link =
      Import(dir, dir.Write("link.yaml", obstacle + attached("wrist_3_link", offset)), "link");
  ASSERT_EQ(in_link.cli.exit_code, 0) << in_link.cli.err;
  // Given in the world at the scene's robot state: the same place on the link.
  const Imported in_world =
      Import(dir, dir.Write("world.yaml", obstacle + attached("world", held)), "world");
  ASSERT_EQ(in_world.cli.exit_code, 0) << in_world.cli.err;
  EXPECT_THAT(in_world.cli.err, HasSubstr("attached object 'part': placed on wrist_3_link from "
                                          "the frame 'world' at robot_state.joint_state"));
  EXPECT_THAT(in_link.cli.err, HasSubstr("ur5/ur5_arm.xml is written out in the scene"));
  CollisionChecker a(alone.scene), l(in_link.scene), w(in_world.scene);
  EXPECT_TRUE(a.IsValid(Home()));
  EXPECT_FALSE(l.IsValid(Home()));
  EXPECT_FALSE(w.IsValid(Home()));
  // It moves with the link.
  Poser pl(*in_link.scene), pw(*in_world.scene);
  for (const JointVector& q : RandomConfigurations(5)) {
    const Eigen::Vector3d expected = pl.Body("wrist_3_link", q) * offset;
    EXPECT_NEAR((pl.Geom("part", q) - expected).norm(), 0, 1e-9);
    EXPECT_NEAR((pw.Geom("part", q) - expected).norm(), 0, 1e-9);
  }
  // Checked against the arm but not its touch links.
  const std::set<std::string> paired = PairedBodies(*in_link.scene, "part");
  EXPECT_TRUE(paired.count("ball") || paired.count("world"));
  EXPECT_FALSE(paired.count("tool0"));
  const int body = mj_name2id(in_link.scene->model(), mjOBJ_BODY, "part");
  ASSERT_GE(body, 0);
  EXPECT_EQ(std::string(mj_id2name(in_link.scene->model(), mjOBJ_BODY,
                                   in_link.scene->model()->body_parentid[body])),
            "wrist_3_link");
}

TEST(MoveItSceneParts, AnAttachedObjectOnTheMoveItRobotFromUrdf) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models is absent";
  testing::TempDir dir;
  // A scene written from a URDF has no <default>: MuJoCo 2.2.2 then knows no class "main".
  const std::string yaml = dir.Write(
      "held.yaml",
      "robot_state:\n  attached_collision_objects:\n    - link_name: robotiq_85_base_link\n"
      "      touch_links: [robotiq_85_base_link]\n      object:\n        id: held\n        "
      "header: {frame_id: robotiq_85_base_link}\n        primitives: [{type: box, dimensions: "
      "[0.05, 0.05, 0.1]}]\n        primitive_poses: [{position: [0.15, 0, 0]}]\n");
  const std::string scene = (dir.path() / "held.xml").string();
  const auto r = RunCli({"scene", "import-moveit", yaml, "--robot", urdf, "--srdf",
                         testing::SharedModel("ur5_robotiq85/ur5.srdf"), "--out", scene});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  SceneOptions o;
  o.tcp = "robotiq_85_base_link";
  const auto s = Scene::Load(scene, o);
  const int body = mj_name2id(s->model(), mjOBJ_BODY, "held");
  ASSERT_GE(body, 0);
  EXPECT_STREQ(mj_id2name(s->model(), mjOBJ_BODY, s->model()->body_parentid[body]),
               "robotiq_85_base_link");
}

TEST(MoveItSceneParts, SceneTextInBothFormatsGivesTheYamlsGeoms) {
  testing::TempDir dir;
  const Imported yaml = Import(dir, kBin, "yaml");
  ASSERT_EQ(yaml.cli.exit_code, 0) << yaml.cli.err;
  for (const char* file : {"box_with_lid.scene", "box_with_lid_old.scene"}) {
    SCOPED_TRACE(file);
    const Imported text = Import(dir, SourcePath(std::string("tests/data/moveit/") + file), "t");
    ASSERT_EQ(text.cli.exit_code, 0) << text.cli.err;
    const mjModel *a = yaml.scene->model(), *b = text.scene->model();
    ASSERT_EQ(a->ngeom, b->ngeom);
    DataPtr da = MakeData(a), db = MakeData(b);
    mj_kinematics(a, da.get());
    mj_kinematics(b, db.get());
    for (int g = 0; g < a->ngeom; ++g) {
      const char* name = mj_id2name(a, mjOBJ_GEOM, g);
      const int h = name ? mj_name2id(b, mjOBJ_GEOM, name) : g;
      ASSERT_GE(h, 0) << name;
      EXPECT_EQ(a->geom_type[g], b->geom_type[h]) << name;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(a->geom_size[3 * g + k], b->geom_size[3 * h + k], 1e-12) << name;
        EXPECT_NEAR(da->geom_xpos[3 * g + k], db->geom_xpos[3 * h + k], 1e-9) << name;
      }
      for (int k = 0; k < 9; ++k) {
        EXPECT_NEAR(da->geom_xmat[9 * g + k], db->geom_xmat[9 * h + k], 1e-9) << name;
      }
    }
  }
  const Imported text = Import(dir, SourcePath("tests/data/moveit/box_with_lid.scene"), "t");
  EXPECT_THAT(text.cli.err, HasSubstr("object 'wall': 1 subframes, not used"));
}

TEST(MoveItSceneParts, BadScenesAreRefusedNamingTheFileKeyOrLine) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "x.xml").string();
  auto import = [&](const std::string& name, const std::string& text) {
    return RunCli({"scene", "import-moveit", dir.Write(name, text), "--robot", kUr5, "--out", out});
  };
  const std::string head = "world:\n  collision_objects:\n    - id: thing\n";
  const std::string pose =
      "      mesh_poses: [{position: [1, 1, 0.1], orientation: [0, 0, 0, 1]}]\n";
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"index.yaml",
       head +
           "      meshes: [{vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], triangles: "
           "[{vertex_indices: [0, 1, 4]}]}]\n" +
           pose,
       "world.collision_objects[0].meshes[0].triangles[0].vertex_indices: vertex index 4 out of "
       "range (the mesh has 4 vertices)"},
      {"flat.yaml",
       head +
           "      meshes: [{vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], triangles: "
           "[{vertex_indices: [0, 1, 2]}]}]\n" +
           pose,
       "world.collision_objects[0].meshes[0].vertices: a degenerate mesh: 4 vertices, expected "
       "at least 4 not in one plane"},
      {"three.yaml",
       head + "      meshes: [{vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]\n" + pose,
       "meshes[0].vertices: a degenerate mesh: 3 vertices"},
      {"poses.yaml", head + "      meshes: [" + CubeMesh(0.1) + ", " + CubeMesh(0.1) + "]\n" + pose,
       "world.collision_objects[0].mesh_poses: expected one pose per entry of meshes (2), got 1"},
      {"mesh_quat.yaml",
       head + "      meshes: [" + CubeMesh(0.1) +
           "]\n      mesh_poses: [{position: [1, 1, 0.1], orientation: [0, 0, 0.01, 1]}]\n",
       "mesh_poses[0].orientation: a quaternion of norm 1.00005"},
      {"coef.yaml",
       head + "      planes: [{coef: [0, 0, 1]}]\n      plane_poses: [{position: [0, 0, 0]}]\n",
       "world.collision_objects[0].planes[0].coef: a plane has 4 coefficients"},
      {"normal.yaml",
       head + "      planes: [{coef: [0, 0, 0, 1]}]\n      plane_poses: [{position: [0, 0, 0]}]\n",
       "planes[0].coef: a plane's normal (a, b, c) must not be zero"},
      {"acm.yaml",
       "world: {}\nallowed_collision_matrix:\n  entry_names: [a, b]\n  entry_values:\n    - "
       "{enabled: [false, true]}\n",
       "allowed_collision_matrix.entry_values: expected one entry per name (2), got 1"},
      {"acm_row.yaml",
       "world: {}\nallowed_collision_matrix:\n  entry_names: [a, b]\n  entry_values:\n    - "
       "{enabled: [false, true]}\n    - {enabled: [true]}\n",
       "allowed_collision_matrix.entry_values[1].enabled: expected 2 true/false values"},
      {"acm_bool.yaml",
       "world: {}\nallowed_collision_matrix:\n  entry_names: [a]\n  entry_values:\n    - "
       "{enabled: [maybe]}\n",
       "entry_values[0].enabled[0]: expected true or false, got 'maybe'"},
      {"link.yaml",
       "robot_state:\n  attached_collision_objects:\n    - link_name: hand\n      object: {id: "
       "p, primitives: [{type: sphere, dimensions: [0.1]}], primitive_poses: [{position: [0, 0, "
       "0]}]}\n",
       "robot_state.attached_collision_objects[0].link_name: 'hand' is not a body of the robot"},
      {"attached_plane.yaml",
       "robot_state:\n  attached_collision_objects:\n    - link_name: tool0\n      object: {id: "
       "p, planes: [{coef: [0, 0, 1, 0]}], plane_poses: [{position: [0, 0, 0]}]}\n",
       "robot_state.attached_collision_objects[0].object.planes[0]: a plane cannot be attached"},
      {"moving.yaml",
       head + "      header: {frame_id: tool0}\n      primitives: [{type: sphere, dimensions: "
              "[0.02]}]\n      primitive_poses: [{position: [0, 0, 0.2]}]\n",
       "its frame 'tool0' moves with the robot: attach it (robot_state.attached_collision_objects "
       "with link_name tool0)"},
      {"shape.scene", "s\n* thing\n1\nellipsoid\n1 2 3\n0 0 0\n0 0 0 1\n0 0 0 0\n.\n",
       "shape.scene: line 4: unknown shape 'ellipsoid'"},
      {"cone.scene", "s\n* thing\n1\ncone\n0.1 0.2\n0 0 0\n0 0 0 1\n0 0 0 0\n.\n",
       "cone.scene: line 4 (cone of 'thing'): a cone: MuJoCo 2.2 has no cone geom"},
      {"short.scene", "s\n* thing\n1\nbox\n0.1 0.2 0.3\n0 0 0\n0 0 0 1\n",
       "short.scene: line 7: expected the box's colour r g b a, but the file ends"},
      {"number.scene", "s\n* thing\n1\nbox\n0.1 zero 0.3\n0 0 0\n0 0 0 1\n0 0 0 0\n.\n",
       "number.scene: line 5: expected a box's size y (a number), got 'zero'"},
      {"quat.scene", "s\n* thing\n1\nbox\n0.1 0.2 0.3\n0 0 0\n0 0 0.1 1\n0 0 0 0\n.\n",
       "quat.scene: line 7: the box's pose: a quaternion of norm 1.00498756"},
      {"marker.scene", "s\n* thing\n1\nbox\n0.1 0.2 0.3\n0 0 0\n0 0 0 1\n0 0 0 0\n+\n",
       "marker.scene: line 9: expected '* ID' (an object) or '.' (the end), got '+'"},
      {"mesh.scene", "s\n* thing\n1\nmesh\n4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 7\n",
       "mesh.scene: line 10: vertex index 7 out of range (the mesh has 4 vertices)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto r = import(c.name, c.text);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expected));
    EXPECT_THAT(r.err, HasSubstr(c.name));
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace urplan
