// The TCP as a site or as a body with an offset (--tcp BODY:X,Y,Z): resolution, poses against
// MuJoCo's own kinematics, and bad specs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <memory>
#include <nlohmann/json.hpp>

#include "src/kinematics/kinematics.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kUrdfArm = SourcePath("tests/data/urdf_arm/arm6.urdf");
const std::string kUr5 = SourcePath("mjcf/ur5.xml");
const char kQ[] = "0.3,-1.2,1.0,-0.5,0.7,2.0";

// A model loaded by MuJoCo alone, with mj_kinematics run at q, for independent references.
class Reference {
 public:
  Reference(const std::string& path, const std::vector<std::string>& joints, const double* q) {
    char error[1000] = "";
    model_.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
    EXPECT_NE(model_.get(), nullptr) << error;
    data_ = MakeData(model_.get());
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const int j = mj_name2id(model_.get(), mjOBJ_JOINT, joints[i].c_str());
      EXPECT_GE(j, 0) << joints[i];
      data_->qpos[model_->jnt_qposadr[j]] = q[i];
    }
    mj_kinematics(model_.get(), data_.get());
  }
  const mjModel* m() const { return model_.get(); }
  const mjData* d() const { return data_.get(); }

 private:
  ModelPtr model_;
  DataPtr data_;
};

const std::vector<std::string> kUrJoints = {"shoulder_pan_joint", "shoulder_lift_joint",
                                            "elbow_joint",        "wrist_1_joint",
                                            "wrist_2_joint",      "wrist_3_joint"};
const double kQValues[] = {0.3, -1.2, 1.0, -0.5, 0.7, 2.0};

// (w, x, y, z) of a JSON quaternion (urplan prints them with w >= 0).
Eigen::Vector4d Quat(const nlohmann::json& q) {
  Eigen::Vector4d out(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                      q[3].get<double>());
  return out;
}

Eigen::Vector4d Positive(const mjtNum* q) {
  Eigen::Vector4d out(q[0], q[1], q[2], q[3]);
  out.normalize();
  return out[0] < 0 ? Eigen::Vector4d(-out) : out;
}

TEST(Tcp, FkOfABodyTcpIsTheBodyPosePlusTheOffset) {
  const auto r = RunCli({"fk", "--scene", kUrdfArm, "--exclude", testing::kUrdfArmExclude, "--tcp",
                         "wrist_3_link:0,0,0.1", "--q", kQ});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["site"], "wrist_3_link:0,0,0.1");

  const Reference ref(kUrdfArm, kUrJoints, kQValues);
  const int body = mj_name2id(ref.m(), mjOBJ_BODY, "wrist_3_link");
  ASSERT_GE(body, 0);
  const mjtNum* x = ref.d()->xpos + 3 * body;
  const mjtNum* R = ref.d()->xmat + 9 * body;  // row-major; the offset is along its z column
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(doc["pos"][i].get<double>(), x[i] + 0.1 * R[3 * i + 2], 1e-12) << i;
  }
  const Eigen::Vector4d expected = Positive(ref.d()->xquat + 4 * body);
  EXPECT_LT((Quat(doc["quat"]) - expected).norm(), 1e-9);
}

TEST(Tcp, ABodyWithoutOffsetIsItsOrigin) {
  // tool0: a URDF link fixed to wrist_3_link, kept as a body (fusestatic off)
  const auto scene = Scene::Load(kUrdfArm, testing::UrdfArmOptions("tool0"));
  ASSERT_TRUE(scene->has_tcp());
  EXPECT_EQ(scene->tcp().site, -1);
  EXPECT_EQ(scene->tcp().pos, Eigen::Vector3d::Zero());
  Kinematics kinematics(scene);
  const Pose pose = kinematics.TcpPose(Eigen::Map<const JointVector>(kQValues));
  const Reference ref(kUrdfArm, kUrJoints, kQValues);
  const int body = mj_name2id(ref.m(), mjOBJ_BODY, "tool0");
  EXPECT_LT((pose.pos - Eigen::Vector3d(ref.d()->xpos + 3 * body)).norm(), 1e-12);
  // The TCP's reach bounds how fast it moves: 0.0823 m beyond wrist_3's origin on its axis.
  EXPECT_GT(scene->tcp_reach()[0], 0.8);
  EXPECT_NEAR(scene->tcp_reach()[5], 0.0823, 1e-9);
}

TEST(Tcp, ASiteTcpIsTheSitePose) {
  const auto r = RunCli({"fk", "--scene", kUr5, "--q", kQ});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["site"], "tcp");
  const Reference ref(kUr5, kUrJoints, kQValues);
  const int site = mj_name2id(ref.m(), mjOBJ_SITE, "tcp");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(doc["pos"][i].get<double>(), ref.d()->site_xpos[3 * site + i], 1e-12);
  }
  mjtNum quat[4];
  mju_mat2Quat(quat, ref.d()->site_xmat + 9 * site);
  EXPECT_LT((Quat(doc["quat"]) - Positive(quat)).norm(), 1e-9);
  // The same point named as a body and offset (tool0 carries the 'tcp' site 0.15 m along z).
  const auto body = RunCli({"fk", "--scene", kUr5, "--q", kQ, "--tcp", "tool0:0,0,0.15"});
  ASSERT_EQ(body.exit_code, 0) << body.err;
  const auto b = nlohmann::json::parse(body.out);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b["pos"][i].get<double>(), doc["pos"][i].get<double>(), 1e-12);
  }
}

TEST(Tcp, MenagerieAttachmentSite) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  const auto r = RunCli({"fk", "--scene", path, "--tcp", "attachment_site", "--q", kQ});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["site"], "attachment_site");
  const Reference ref(path, kUrJoints, kQValues);
  const int site = mj_name2id(ref.m(), mjOBJ_SITE, "attachment_site");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(doc["pos"][i].get<double>(), ref.d()->site_xpos[3 * site + i], 1e-12);
  }
}

TEST(Tcp, BadSpecsAreBadInputNamingTheText) {
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"--tcp", "nosuch"},
       "no site or body named 'nosuch' for the TCP; sites are: (none); bodies are: "
       "base_link, shoulder_link"},
      {{"--tcp", "nosuch:0,0,0.1"}, "TCP 'nosuch:0,0,0.1': no body named 'nosuch'; sites are"},
      {{"--tcp", "wrist_3_link:1,2"},
       "TCP 'wrist_3_link:1,2': the offset after ':' (X,Y,Z in metres, in the body's frame) has 2 "
       "values; expected X,Y,Z"},
      {{"--tcp", "wrist_3_link:nan,0,0"},
       "TCP 'wrist_3_link:nan,0,0': the offset after ':' (X,Y,Z in metres, in the body's frame): "
       "value 1 is not a finite number"},
      {{"--tcp", "wrist_3_link:"}, "TCP 'wrist_3_link:': the offset after ':'"},
      {{"--tcp", "wrist_3_link:0,0,x"}, "value 3 ('x') is not a number"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {
        "fk", "--scene", kUrdfArm, "--exclude", testing::kUrdfArmExclude, "--q", "0,0,0,0,0,0"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << c.args[1];
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args[1];
    EXPECT_THAT(r.err, HasSubstr(kUrdfArm)) << c.args[1];
    EXPECT_TRUE(r.out.empty()) << c.args[1];
  }
  // A malformed offset is refused even by commands that do not need the TCP.
  const auto check = RunCli({"check", "--scene", kUrdfArm, "--exclude", testing::kUrdfArmExclude,
                             "--q", "0,-90,90,0,0,0", "--deg", "--tcp", "wrist_3_link:1"});
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_THAT(check.err, HasSubstr("has 1 values; expected X,Y,Z"));
}

TEST(Tcp, ProblemFieldTakesABodyAndOffset) {
  testing::TempDir dir;
  const std::string good = dir.Write(
      "good.json", "{\"scene\": \"" + kUrdfArm +
                       "\", \"start_deg\": [0, -90, 90, -90, -90, 0], \"goal_deg\": [0, -90, 90, "
                       "-90, -90, 0], \"tcp_site\": \"wrist_3_link:0,0,0.1\", \"exclude\": "
                       "[\"base_link:shoulder_link\"]}");
  const auto r = RunCli({"check", "--problem", good});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["start"]["tcp"]["site"], "wrist_3_link:0,0,0.1");
  const std::string bad = dir.Write(
      "bad.json", "{\"scene\": \"" + kUrdfArm +
                      "\", \"start_deg\": [0, -90, 90, -90, -90, 0], \"goal_deg\": [0, -90, 90, "
                      "-90, -90, 0], \"tcp_site\": \"wrist_3_link:1,2\", \"exclude\": "
                      "[[\"base_link\", \"shoulder_link\"]]}");
  const auto b = RunCli({"check", "--problem", bad});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.err, HasSubstr("TCP 'wrist_3_link:1,2'"));
}

}  // namespace
}  // namespace urplan
