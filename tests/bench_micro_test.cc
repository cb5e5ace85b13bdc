// The micro benchmarks of src/app/bench_micro.h and src/app/bench_play.h, called directly with
// tiny budgets: the keys of each document in the order --json prints them, the counts that do not
// depend on the clock, and the timings only as positive and finite.
#include "src/app/bench_micro.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/bench_play.h"
#include "src/core/types.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using testing::SourcePath;

std::vector<std::string> Keys(const nlohmann::ordered_json& doc) {
  std::vector<std::string> keys;
  for (const auto& item : doc.items()) keys.push_back(item.key());
  return keys;
}

// A wall-clock figure: all a test may say of it is that it is a positive, finite number.
void ExpectRate(const nlohmann::ordered_json& doc, const std::string& key) {
  ASSERT_TRUE(doc.contains(key)) << key;
  ASSERT_TRUE(doc[key].is_number()) << key;
  const double value = doc[key].get<double>();
  EXPECT_TRUE(std::isfinite(value)) << key << " = " << value;
  EXPECT_GT(value, 0.0) << key;
}

CheckerBenchRequest SeedChecker() {
  CheckerBenchRequest request;
  request.scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  request.configs = 200;
  request.seconds = 0.05;
  return request;
}

TEST(BenchMicro, CheckerFigures) {
  const CheckerBenchRequest request = SeedChecker();
  const CheckerBenchResult result = BenchChecker(request);
  const nlohmann::ordered_json& doc = result.figures;
  EXPECT_THAT(Keys(doc),
              ElementsAreArray({"scene", "configs", "seed", "valid_fraction", "pairs",
                                "checks_per_s", "floor_checks_per_s", "ratio", "valid_checks_per_s",
                                "valid_floor_checks_per_s", "valid_ratio", "distance_cap",
                                "distances_per_s", "margin_floor_per_s", "valid_distances_per_s",
                                "valid_margin_floor_per_s"}));
  const auto scene = Scene::Load(request.scene);
  EXPECT_EQ(doc["scene"], scene->path());
  EXPECT_EQ(doc["configs"], 200);
  EXPECT_EQ(doc["seed"], 1);
  EXPECT_EQ(doc["pairs"].get<std::size_t>(), scene->collision_pairs().size());
  EXPECT_GT(doc["pairs"].get<std::size_t>(), 0u);
  const double valid_fraction = doc["valid_fraction"].get<double>();
  EXPECT_GT(valid_fraction, 0.0);
  EXPECT_LT(valid_fraction, 1.0);
  EXPECT_DOUBLE_EQ(valid_fraction, static_cast<double>(result.valid_configs) / 200);
  EXPECT_DOUBLE_EQ(doc["distance_cap"].get<double>(), 0.2);
  for (const char* key :
       {"checks_per_s", "floor_checks_per_s", "ratio", "valid_checks_per_s",
        "valid_floor_checks_per_s", "valid_ratio", "distances_per_s", "margin_floor_per_s",
        "valid_distances_per_s", "valid_margin_floor_per_s"}) {
    ExpectRate(doc, key);
  }
  EXPECT_DOUBLE_EQ(doc["ratio"].get<double>(),
                   doc["checks_per_s"].get<double>() / doc["floor_checks_per_s"].get<double>());
  EXPECT_DOUBLE_EQ(
      doc["valid_ratio"].get<double>(),
      doc["valid_checks_per_s"].get<double>() / doc["valid_floor_checks_per_s"].get<double>());
  // The seed scene's contact buffer is large enough: no warning.
  EXPECT_THAT(result.notes, ::testing::IsEmpty());
}

TEST(BenchMicro, CheckerConfigurationsFollowTheSeed) {
  CheckerBenchRequest request = SeedChecker();
  request.seconds = 0.01;
  const CheckerBenchResult a = BenchChecker(request);
  const CheckerBenchResult b = BenchChecker(request);
  EXPECT_EQ(a.valid_configs, b.valid_configs);
  EXPECT_EQ(a.figures["valid_fraction"], b.figures["valid_fraction"]);
  request.seed = 7;
  request.configs = 50;
  const CheckerBenchResult c = BenchChecker(request);
  EXPECT_EQ(c.figures["seed"], 7);
  EXPECT_EQ(c.figures["configs"], 50);
  EXPECT_LE(c.valid_configs, 50u);
  EXPECT_DOUBLE_EQ(c.figures["valid_fraction"].get<double>(),
                   static_cast<double>(c.valid_configs) / 50);
}

TEST(BenchMicro, CheckerRefusesBadRequests) {
  CheckerBenchRequest request = SeedChecker();
  request.configs = 0;
  EXPECT_THROW(BenchChecker(request), InputError);
  request = SeedChecker();
  request.seconds = 0.0;
  EXPECT_THROW(BenchChecker(request), InputError);
  request = SeedChecker();
  request.scene = SourcePath("mjcf/scenes/no_such_scene.xml");
  EXPECT_THROW(BenchChecker(request), InputError);
}

TEST(BenchMicro, VerifyFigures) {
  VerifyBenchRequest request;
  request.problem = SourcePath("mjcf/problems/seed.json");
  request.runs = 3;
  const nlohmann::ordered_json doc = BenchVerify(request);
  EXPECT_THAT(Keys(doc), ElementsAreArray({"problem", "r", "paths", "verified", "median_ms",
                                           "max_ms", "median_checks"}));
  EXPECT_EQ(doc["problem"], request.problem);
  EXPECT_EQ(doc["r"].get<double>(), 0.0);
  EXPECT_EQ(doc["paths"], 3);
  EXPECT_EQ(doc["verified"], 3);
  ExpectRate(doc, "median_ms");
  ExpectRate(doc, "max_ms");
  EXPECT_GE(doc["max_ms"].get<double>(), doc["median_ms"].get<double>());
  EXPECT_GT(doc["median_checks"].get<double>(), 0.0);
  // The checks do not depend on the clock: the same paths, the same checks.
  EXPECT_EQ(BenchVerify(request)["median_checks"], doc["median_checks"]);

  // With a blend radius the blended corners are certified too: more checks, still verified.
  request.r = 0.02;
  const nlohmann::ordered_json blended = BenchVerify(request);
  EXPECT_DOUBLE_EQ(blended["r"].get<double>(), 0.02);
  EXPECT_EQ(blended["paths"], 3);
  EXPECT_EQ(blended["verified"], 3);
  EXPECT_GT(blended["median_checks"].get<double>(), doc["median_checks"].get<double>());
}

TEST(BenchMicro, VerifyRefusesBadRequests) {
  VerifyBenchRequest request;
  request.problem = SourcePath("mjcf/problems/seed.json");
  request.runs = 0;
  EXPECT_THROW(BenchVerify(request), InputError);
  request.runs = 1;
  request.problem = SourcePath("mjcf/problems/no_such_problem.json");
  EXPECT_THROW(BenchVerify(request), InputError);
}

TEST(BenchMicro, IkFiguresWithTheClosedForm) {
  IkBenchRequest request;
  request.scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  request.poses = 20;
  request.numeric_poses = 2;
  request.restarts = 4;
  const IkBenchResult result = BenchIk(request);
  const nlohmann::ordered_json& doc = result.figures;
  EXPECT_THAT(
      Keys(doc),
      ElementsAreArray({"scene", "site", "closed_form", "poses", "closed_form_branches_us_per_pose",
                        "closed_form_us_per_pose", "closed_form_with_copies_us_per_pose",
                        "solutions_per_pose", "solutions_with_copies_per_pose", "numeric_poses",
                        "numeric_restarts", "numeric_ms_per_pose", "numeric_solutions_per_pose",
                        "numeric_ms_per_solution", "numeric_newton_steps_per_pose",
                        "numeric_us_per_newton_step"}));
  EXPECT_EQ(doc["site"], "tcp");
  EXPECT_EQ(doc["closed_form"], true);
  EXPECT_EQ(result.structure_note, "");
  EXPECT_EQ(doc["poses"], 20);
  // Every pose is of a configuration within the limits: at least that one solution, at most the
  // eight branches; the 2 pi copies only add.
  const double solutions = doc["solutions_per_pose"].get<double>();
  EXPECT_GE(solutions, 1.0);
  EXPECT_LE(solutions, 8.0);
  EXPECT_GE(doc["solutions_with_copies_per_pose"].get<double>(), solutions);
  EXPECT_EQ(doc["numeric_poses"], 2);
  EXPECT_EQ(doc["numeric_restarts"], 4);
  EXPECT_GT(doc["numeric_solutions_per_pose"].get<double>(), 0.0);
  EXPECT_GT(doc["numeric_newton_steps_per_pose"].get<double>(), 0.0);
  for (const char* key : {"closed_form_branches_us_per_pose", "closed_form_us_per_pose",
                          "closed_form_with_copies_us_per_pose", "numeric_ms_per_pose",
                          "numeric_ms_per_solution", "numeric_us_per_newton_step"}) {
    ExpectRate(doc, key);
  }
  // The counts follow the seed, not the clock.
  const IkBenchResult again = BenchIk(request);
  EXPECT_EQ(again.figures["solutions_per_pose"], doc["solutions_per_pose"]);
  EXPECT_EQ(again.figures["numeric_newton_steps_per_pose"], doc["numeric_newton_steps_per_pose"]);
}

TEST(BenchMicro, IkNumericOnlyForAnArmWithoutTheClosedForm) {
  IkBenchRequest request;
  request.scene = SourcePath("tests/data/offset_arm/offset_arm.xml");
  request.poses = 3;
  request.numeric_poses = 5;  // more than there are poses: all three
  request.restarts = 2;
  const IkBenchResult result = BenchIk(request);
  const nlohmann::ordered_json& doc = result.figures;
  EXPECT_THAT(Keys(doc),
              ElementsAreArray({"scene", "site", "closed_form", "numeric_poses", "numeric_restarts",
                                "numeric_ms_per_pose", "numeric_solutions_per_pose",
                                "numeric_ms_per_solution", "numeric_newton_steps_per_pose",
                                "numeric_us_per_newton_step"}));
  EXPECT_EQ(doc["closed_form"], false);
  EXPECT_THAT(result.structure_note, HasSubstr("parallel"));
  EXPECT_EQ(doc["numeric_poses"], 3);
  EXPECT_EQ(doc["numeric_restarts"], 2);
  ExpectRate(doc, "numeric_ms_per_pose");
}

TEST(BenchMicro, IkWithoutNumericPoses) {
  IkBenchRequest request;
  request.scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  request.poses = 5;
  request.numeric_poses = 0;
  const nlohmann::ordered_json doc = BenchIk(request).figures;
  EXPECT_EQ(doc["numeric_poses"], 0);
  EXPECT_EQ(doc["numeric_solutions_per_pose"].get<double>(), 0.0);
  EXPECT_EQ(doc["numeric_ms_per_solution"].get<double>(), 0.0);
  EXPECT_EQ(doc["numeric_newton_steps_per_pose"].get<double>(), 0.0);
  EXPECT_EQ(doc["numeric_us_per_newton_step"].get<double>(), 0.0);
}

TEST(BenchMicro, IkRefusesBadRequests) {
  IkBenchRequest request;
  request.scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  request.poses = 5;
  request.numeric_poses = 0;
  request.site = "nosite";
  try {
    BenchIk(request);
    ADD_FAILURE() << "an unknown site was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'nosite'"));
  }
  request.site = "";
  request.poses = 0;
  EXPECT_THROW(BenchIk(request), InputError);
}

#ifdef URPLAN_HAVE_RENDER
TEST(BenchMicro, PlayFigures) {
  PlayBenchRequest request;
  request.problem = SourcePath("mjcf/problems/seed.json");
  request.width = 32;
  request.height = 24;
  request.frames = 4;
  const nlohmann::ordered_json doc = BenchPlay(request);
  EXPECT_THAT(Keys(doc),
              ElementsAreArray({"renderer", "platform", "software_renderer", "quality", "width",
                                "height", "frames", "render_fps", "png_fps", "png_kib_per_frame"}));
  EXPECT_FALSE(doc["renderer"].get<std::string>().empty());
  EXPECT_EQ(doc["quality"], "fast");
  EXPECT_EQ(doc["width"], 32);
  EXPECT_EQ(doc["height"], 24);
  EXPECT_EQ(doc["frames"], 4);
  ExpectRate(doc, "render_fps");
  ExpectRate(doc, "png_fps");
  ExpectRate(doc, "png_kib_per_frame");
}

TEST(BenchMicro, PlayRefusesBadRequests) {
  PlayBenchRequest request;
  request.problem = SourcePath("mjcf/problems/seed.json");
  request.quality = "best";
  EXPECT_THROW(BenchPlay(request), InputError);
  request.quality = "fast";
  request.frames = 1;
  EXPECT_THROW(BenchPlay(request), InputError);
  request.frames = 4;
  request.trajectory = SourcePath("tests/data/no_such_trajectory.json");
  EXPECT_THROW(BenchPlay(request), InputError);
}
#endif  // URPLAN_HAVE_RENDER

}  // namespace
}  // namespace urplan
