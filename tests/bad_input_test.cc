// The bad-input suite: every command given broken, hostile or impossible input answers with one
// clear message (the expected fragment), the expected exit status, and leaves no output file,
// no temporary file, and every input as it was. Also: SIGINT/SIGTERM during export and play.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "tests/test_util.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;
using testing::CliProcess;
using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kSeedProblem = SourcePath("mjcf/problems/seed.json");

// The files the cases use, made once: a planned seed trajectory and its program, and broken
// variants of each.
struct Files {
  testing::TempDir dir;
  std::string Path(const std::string& name) const { return (dir.path() / name).string(); }
  std::string trajectory, script, scene;

  Files() {
    trajectory = Path("seed.json");
    script = Path("seed.script");
    const auto plan = RunCli({"plan", "--problem", kSeedProblem, "--out", trajectory});
    if (plan.exit_code != 0) throw std::runtime_error("plan failed: " + plan.err);
    const auto exp = RunCli({"export", "--scene", kSeedScene, trajectory, "--out", script});
    if (exp.exit_code != 0) throw std::runtime_error("export failed: " + exp.err);
    // A copy of the project's models, so that edits (refused, all of them) could touch it.
    fs::copy(SourcePath("mjcf"), dir.path() / "mjcf", fs::copy_options::recursive);
    scene = Path("mjcf/scenes/seed_workspace.xml");
    const nlohmann::json doc = nlohmann::json::parse(ReadFile(trajectory));
    const std::string text = ReadFile(script);

    dir.Write("empty.json", "");
    std::string binary(4096, '\0');
    for (std::size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>(i * 131 + 7);
    dir.Write("binary.json", binary);
    dir.Write("binary.csv", binary);
    dir.Write("huge.json", "");
    fs::resize_file(Path("huge.json"), std::uintmax_t{300} << 20);  // sparse: no disk used
    auto other = doc;
    other["joint_names"] = {"j1", "j2", "j3", "j4", "j5", "j6"};
    dir.Write("other_robot.json", other.dump());
    auto five = doc;
    five["points"][1]["positions"].erase(5);
    dir.Write("five.json", five.dump());
    std::string huge_number = doc.dump();
    const std::size_t at = huge_number.find("\"positions\":[") + 13;
    huge_number.insert(at, "1e999,");
    dir.Write("overflow.json", huge_number);
    auto outside = doc;
    outside["points"][1]["positions"][2] = 4.0;  // elbow beyond ±π
    dir.Write("outside.json", outside.dump());
    auto collide = doc;
    collide["points"].insert(collide["points"].begin() + 1,
                             nlohmann::json{{"positions", {0, 0, 0, 0, 0, 0}}});
    dir.Write("collides.json", collide.dump());
    dir.Write("no_points.json", R"({"format": "urplan-trajectory", "version": 1, "points": []})");
    dir.Write("version2.json", R"({"format": "urplan-trajectory", "version": 2, "points": []})");

    std::string movel = text;
    movel.replace(movel.find("movej("), 6, "movel(");
    dir.Write("movel.script", movel);
    std::string five_joints = text;
    const std::size_t open = five_joints.find("movej([") + 7;
    five_joints.erase(open, five_joints.find(',', open) - open + 1);
    dir.Write("five_joints.script", five_joints);
    std::string tampered = text;
    const std::size_t digit = tampered.find_first_of("123456789", tampered.find("movej(["));
    tampered[digit] = tampered[digit] == '9' ? '8' : static_cast<char>(tampered[digit] + 1);
    dir.Write("tampered.script", tampered);
    dir.Write("bare.script", "movej([0,0,0,0,0,0], a=1, v=1, t=0, r=0)\nsleep(2.0)\n");

    dir.Write("no_arm.xml",
              "<mujoco>\n  <worldbody>\n    <geom type=\"box\" size=\"1 1 1\"/>\n  </worldbody>\n"
              "</mujoco>\n");
    dir.Write("broken.xml", "<mujoco>\n<worldbody>\n<geom size=\"1\">\n");
    dir.Write("start_collides.json",
              "{\"scene\": \"" + kSeedScene +
                  "\", \"start\": [0,0,0,0,0,0], \"goal_deg\": [-150,-80,75,-85,-90,0]}");
    dir.Write("bad.csv", "x1,y1,z1,x2,y2,z2,r\n0,0,0,0,0,1,0.05\n0,0,zero,0,0,1,0.05\n");
    dir.Write("nan.csv", "0,0,0,0,0,1,nan\n");
    dir.Write("negative.json", "[[0,0,0,0,0,1,-0.1]]");
    std::string many;
    for (int i = 0; i < 20001; ++i)
      many += "2,2," + std::to_string(i) + ",2,3," + std::to_string(i) + ",0.01\n";
    dir.Write("many.csv", many);
    dir.Write("a_file", "not a folder");
  }
};

Files& F() {
  static Files files;
  return files;
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;  // "@NAME" is the fixture file NAME
  int exit_code;
  std::string message;                   // a fragment of stderr
  std::vector<std::string> absent = {};  // outputs that must not exist afterwards ("@NAME")
};

void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

std::string Resolve(const std::string& arg) {
  return arg.size() > 1 && arg[0] == '@' ? F().Path(arg.substr(1)) : arg;
}

// Every file of the fixture folder with its bytes: nothing may change.
std::map<std::string, std::string> Snapshot() {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(F().dir.path())) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    files[entry.path().string()] = name == "huge.json" ? "(sparse)" : ReadFile(entry.path());
  }
  return files;
}

class BadInputSuite : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputSuite, OneClearMessageNoOutputInputsUntouched) {
  const BadInput& c = GetParam();
  std::vector<std::string> args;
  for (const std::string& a : c.args) args.push_back(Resolve(a));
  const auto before = Snapshot();
  const auto r = RunCli(args);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  EXPECT_THAT(r.err, HasSubstr(c.message));
  EXPECT_FALSE(r.err.empty());
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("internal error")));
  for (const std::string& out : c.absent) EXPECT_FALSE(fs::exists(Resolve(out))) << out;
  // Inputs as they were, and nothing new (no temporaries) in the folder.
  EXPECT_EQ(Snapshot(), before);
}

std::vector<BadInput> Cases() {
  const std::string q0 = "0,0,0,0,0,0";
  const std::string seed_start = "-2.618,-1.396,1.309,-1.484,-1.571,0";
  return {
      // Files: missing, empty, binary, huge, a folder.
      {"verify_missing",
       {"verify", "--scene", kSeedScene, "@nope.json"},
       2,
       "nope.json: cannot be read"},
      {"verify_empty",
       {"verify", "--scene", kSeedScene, "@empty.json"},
       2,
       "empty.json: the file is empty"},
      {"verify_binary",
       {"verify", "--scene", kSeedScene, "@binary.json"},
       2,
       "binary.json: not valid JSON"},
      {"verify_huge",
       {"verify", "--scene", kSeedScene, "@huge.json"},
       2,
       "huge.json: 300 MiB, more than the 256 MiB"},
      {"verify_folder", {"verify", "--scene", kSeedScene, "@mjcf"}, 2, "is a folder, not a file"},
      {"check_problem_empty",
       {"check", "--problem", "@empty.json"},
       2,
       "empty.json: the file is empty"},
      {"check_problem_huge", {"check", "--problem", "@huge.json"}, 2, "more than the 256 MiB"},
      {"scene_binary", {"check", "--scene", "@binary.json", "--q", q0}, 2, "binary.json"},
      {"scene_missing", {"fk", "--scene", "@nope.xml", "--q", q0}, 2, "nope.xml: no such file"},
      {"scene_broken_xml", {"scene", "list", "@broken.xml"}, 2, "broken.xml"},
      {"scene_no_arm", {"check", "--scene", "@no_arm.xml", "--q", q0}, 2, "cannot find the arm"},
      {"verify_no_arm",
       {"verify", "--scene", "@no_arm.xml", "@seed.json"},
       2,
       "cannot find the arm"},
      {"mount_no_arm",
       {"scene", "mount", "@no_arm.xml", "--yaw-deg", "10", "--out", "@m.xml"},
       2,
       "no robot arm",
       {"@m.xml"}},
      // Trajectories: another robot, wrong counts, non-finite, limits, collisions.
      {"trajectory_other_robot",
       {"verify", "--scene", kSeedScene, "@other_robot.json"},
       2,
       "are not the scene's arm joints"},
      {"trajectory_five",
       {"verify", "--scene", kSeedScene, "@five.json"},
       2,
       "points[1].positions must be an array of 6 numbers"},
      {"trajectory_overflow",
       {"verify", "--scene", kSeedScene, "@overflow.json"},
       2,
       "overflow.json"},
      {"trajectory_no_points",
       {"verify", "--scene", kSeedScene, "@no_points.json"},
       2,
       "has no points"},
      {"trajectory_version",
       {"verify", "--scene", kSeedScene, "@version2.json"},
       2,
       "field 'version' must be 1"},
      {"trajectory_outside_limits",
       {"verify", "--scene", kSeedScene, "@outside.json"},
       1,
       "elbow_joint"},
      {"trajectory_collides",
       {"verify", "--scene", kSeedScene, "@collides.json"},
       1,
       "obs_pillar_br vs wrist_3_col in contact"},
      {"play_other_robot",
       {"play", "--scene", kSeedScene, "@other_robot.json", "--image", "@o.png"},
       2,
       "are not the scene's arm joints",
       {"@o.png"}},
      // URScript programs.
      {"script_unknown_command",
       {"verify", "--scene", kSeedScene, "@movel.script"},
       2,
       "movel needs a pose p[x, y, z, rx, ry, rz]"},
      {"script_five_joints",
       {"verify", "--scene", kSeedScene, "@five_joints.script"},
       2,
       "five_joints.script:28: expected ',' between joint positions (movej needs 6)"},
      {"send_unknown_command",
       {"send", "@movel.script", "--host", "127.0.0.1"},
       2,
       "movel needs a pose p[x, y, z, rx, ry, rz]"},
      {"send_tampered", {"send", "@tampered.script", "--host", "127.0.0.1"}, 1, "stamp"},
      {"send_bare",
       {"send", "@bare.script", "--host", "127.0.0.1"},
       2,
       "not a def ... end program"},
      {"send_port_zero",
       {"send", "@seed.script", "--host", "127.0.0.1", "--port", "0"},
       2,
       "--port"},
      {"send_other_scene",
       {"send", "@seed.script", "--host", "127.0.0.1", "--scene", "@no_arm.xml"},
       1,
       "scene"},
      {"send_rtde_port_zero",
       {"send", "@seed.script", "--host", "127.0.0.1", "--rtde-port", "0"},
       2,
       "--rtde-port"},
      {"send_tolerance_too_wide",
       {"send", "@seed.script", "--host", "127.0.0.1", "--tolerance", "0.6"},
       2,
       "--tolerance"},
      {"send_tolerance_nan",
       {"send", "@seed.script", "--host", "127.0.0.1", "--tolerance", "nan"},
       2,
       "--tolerance"},
      {"status_no_host", {"status"}, 2, "--host is required"},
      {"status_port_zero", {"status", "--host", "127.0.0.1", "--port", "0"}, 2, "--port"},
      {"status_timeout_zero", {"status", "--host", "127.0.0.1", "--timeout", "0"}, 2, "--timeout"},
      {"status_unknown_option", {"status", "--host", "127.0.0.1", "--pose"}, 2, "--pose"},
      {"export_start_tolerance_nan",
       {"export", "--scene", kSeedScene, "@seed.json", "--out", "@x.script", "--start-tolerance",
        "nan"},
       2,
       "--start-tolerance"},
      // Planning.
      {"plan_unknown_planner",
       {"plan", "--problem", kSeedProblem, "--planner", "astar", "--out", "@p.json"},
       2,
       "unknown planner 'astar'; planners are: rrt, rrt-connect, pf",
       {"@p.json"}},
      {"plan_start_collides",
       {"plan", "--problem", "@start_collides.json", "--out", "@p.json"},
       2,
       "start is in collision",
       {"@p.json"}},
      {"plan_goal_nan",
       {"plan", "--scene", kSeedScene, "--start", seed_start, "--goal", "0,0,nan,0,0,0", "--out",
        "@p.json"},
       2,
       "--goal: value 3 is not a finite number",
       {"@p.json"}},
      {"plan_seven_joints",
       {"plan", "--scene", kSeedScene, "--start", seed_start + ",0", "--goal", q0, "--out",
        "@p.json"},
       2,
       "--start has 7 values; expected 6",
       {"@p.json"}},
      {"plan_unwritable_out",
       {"plan", "--problem", kSeedProblem, "--out", "@a_file/p.json"},
       2,
       "cannot write",
       {}},
      {"plan_unwritable_csv",
       {"plan", "--problem", kSeedProblem, "--out", "@p.json", "--csv", "@a_file/p.csv"},
       2,
       "cannot write",
       {"@p.json"}},
      {"plan_time_limit_huge",
       {"plan", "--problem", kSeedProblem, "--time-limit", "1e9", "--out", "@p.json"},
       2,
       "--time-limit",
       {"@p.json"}},
      {"plan_unknown_option",
       {"plan", "--problem", kSeedProblem, "--turbo", "--out", "@p.json"},
       2,
       "--turbo",
       {"@p.json"}},
      // Export.
      {"export_unwritable",
       {"export", "--scene", kSeedScene, "@seed.json", "--out", "@a_file/x.script"},
       2,
       "cannot write",
       {}},
      {"export_missing_folder",
       {"export", "--scene", kSeedScene, "@seed.json", "--out", "@no/such/x.script"},
       2,
       "cannot write",
       {"@no"}},
      {"export_collides",
       {"export", "--scene", kSeedScene, "@collides.json", "--out", "@x.script"},
       1,
       "not verified; nothing written",
       {"@x.script"}},
      {"export_bad_name",
       {"export", "--scene", kSeedScene, "@seed.json", "--out", "@x.script", "--name", "9 lives"},
       2,
       "--name '9 lives' must be",
       {"@x.script"}},
      {"export_blend_too_big",
       {"export", "--scene", kSeedScene, "@seed.json", "--out", "@x.script", "--r", "5"},
       2,
       "--r",
       {"@x.script"}},
      {"export_five",
       {"export", "--scene", kSeedScene, "@five.json", "--out", "@x.script"},
       2,
       "must be an array of 6 numbers",
       {"@x.script"}},
      // Playback.
      {"play_tiny_image",
       {"play", "--scene", kSeedScene, "@seed.json", "--image", "@i.png", "--width", "8"},
       2,
       "--width",
       {"@i.png"}},
      {"play_huge_image",
       {"play", "--scene", kSeedScene, "@seed.json", "--image", "@i.png", "--height", "100000"},
       2,
       "--height",
       {"@i.png"}},
      {"play_two_outputs",
       {"play", "--scene", kSeedScene, "@seed.json", "--image", "@i.png", "--frames", "@f"},
       2,
       "exactly one of",
       {"@i.png", "@f"}},
      {"play_unknown_camera",
       {"play", "--scene", kSeedScene, "@seed.json", "--image", "@i.png", "--camera", "drone"},
       2,
       "drone",
       {"@i.png"}},
      {"play_frames_under_file",
       {"play", "--scene", kSeedScene, "@seed.json", "--frames", "@a_file/f"},
       2,
       "cannot create the frame folder",
       {}},
      {"play_fps_zero",
       {"play", "--scene", kSeedScene, "@seed.json", "--frames", "@f", "--fps", "0"},
       2,
       "--fps",
       {"@f"}},
      // Scene editing.
      {"scene_add_nan_radius",
       {"scene", "add-capsule", "@mjcf/scenes/seed_workspace.xml", "--from", "0.5,0,0.1", "--to",
        "0.5,0,0.5", "--radius", "nan"},
       2,
       "radius"},
      {"scene_add_negative_radius",
       {"scene", "add-capsule", "@mjcf/scenes/seed_workspace.xml", "--from", "0.5,0,0.1", "--to",
        "0.5,0,0.5", "--radius", "-0.1"},
       2,
       "radius"},
      {"scene_add_two_coordinates",
       {"scene", "add-capsule", "@mjcf/scenes/seed_workspace.xml", "--from", "0.5,0", "--to",
        "0.5,0,0.5", "--radius", "0.1"},
       2,
       "--from"},
      {"scene_remove_unknown",
       {"scene", "remove", "@mjcf/scenes/seed_workspace.xml", "ghost"},
       2,
       "ghost"},
      {"scene_import_bad_csv",
       {"scene", "import", "@mjcf/scenes/seed_workspace.xml", "@bad.csv"},
       2,
       "bad.csv:3"},
      {"scene_import_nan",
       {"scene", "import", "@mjcf/scenes/seed_workspace.xml", "@nan.csv"},
       2,
       "nan.csv:1"},
      {"scene_import_negative",
       {"scene", "import", "@mjcf/scenes/seed_workspace.xml", "@negative.json"},
       2,
       "radius must be > 0"},
      {"scene_import_binary",
       {"scene", "import", "@mjcf/scenes/seed_workspace.xml", "@binary.csv"},
       2,
       "a binary file"},
      {"scene_import_too_many",
       {"scene", "import", "@mjcf/scenes/seed_workspace.xml", "@many.csv"},
       2,
       "20001 obstacles, more than the 20000"},
      {"scene_export_unwritable",
       {"scene", "export", "@mjcf/scenes/seed_workspace.xml", "--out", "@a_file/o.csv"},
       2,
       "cannot write"},
      {"scene_new_missing_robot",
       {"scene", "new", "--robot", "@nope.xml", "--out", "@n.xml"},
       2,
       "nope.xml",
       {"@n.xml"}},
      {"scene_unknown_subcommand",
       {"scene", "paint", "@mjcf/scenes/seed_workspace.xml"},
       2,
       "urplan scene: unknown command 'paint'; commands are: new, import-moveit, list"},
      // Benchmarks.
      {"bench_unknown_planner",
       {"bench", "--problem", kSeedProblem, "--planners", "astar", "--out", "@b"},
       2,
       "unknown planner 'astar'",
       {"@b"}},
      {"bench_zero_runs",
       {"bench", "--problem", kSeedProblem, "--runs", "0", "--out", "@b"},
       2,
       "--runs",
       {"@b"}},
      {"bench_out_under_file",
       {"bench", "--problem", kSeedProblem, "--planners", "rrt-connect", "--runs", "1", "--out",
        "@a_file/b"},
       2,
       "cannot create the folder"},
      {"bench_generate_too_many",
       {"bench", "generate", "--obstacles", "5000", "--out", "@g"},
       2,
       "--obstacles",
       {"@g"}},
      {"bench_plan_missing_problem",
       {"bench", "plan", "--problem", "@nope.json"},
       2,
       "nope.json: cannot be read"},
  };
}

INSTANTIATE_TEST_SUITE_P(All, BadInputSuite, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.name; });

TEST(BadInputSuite, HasAtLeastFortyCasesAcrossEveryCommand) {
  std::set<std::string> commands;
  for (const BadInput& c : Cases()) commands.insert(c.args.empty() ? "" : c.args[0]);
  EXPECT_GE(Cases().size(), 40u);
  for (const char* command :
       {"fk", "check", "plan", "verify", "export", "send", "status", "play", "scene", "bench"}) {
    EXPECT_TRUE(commands.count(command)) << command;
  }
}

// Everything in the folder.
std::vector<std::string> Leftovers(const fs::path& folder) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    out.push_back(entry.path().filename().string());
  }
  return out;
}

// A long playback (the seed path at 200 fps) interrupted once frames have appeared.
void InterruptPlayback(int signal, const std::vector<std::string>& output_args,
                       const fs::path& out_folder, const std::function<bool()>& started) {
  CliProcess play([&] {
    std::vector<std::string> args = {"play",     "--scene", kSeedScene, F().trajectory,
                                     "--fps",    "200",     "--width",  "160",
                                     "--height", "120",     "--quiet"};
    args.insert(args.end(), output_args.begin(), output_args.end());
    return args;
  }());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!started() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(started()) << play.Stderr();
  play.Signal(signal);
  const auto r = play.Wait();
  EXPECT_EQ(r.exit_code, 128 + signal) << r.err;
  EXPECT_THAT(r.err, HasSubstr("interrupted by"));
  EXPECT_TRUE(Leftovers(out_folder).empty()) << ::testing::PrintToString(Leftovers(out_folder));
}

bool HavePlayback() { return RunCli({"play", "--help"}).exit_code == 0; }

TEST(Interrupt, PlaybackFramesRemovedOnSigint) {
  if (!HavePlayback()) GTEST_SKIP() << "built without playback (URPLAN_RENDER=OFF)";
  testing::TempDir dir;
  const fs::path frames = dir.path() / "frames";
  InterruptPlayback(SIGINT, {"--frames", frames.string()}, dir.path(),
                    [&] { return fs::exists(frames / "frame_00005.png"); });
  EXPECT_FALSE(fs::exists(frames));  // made by the playback, so removed with its frames
}

TEST(Interrupt, PlaybackVideoRemovedOnSigterm) {
  if (!HavePlayback()) GTEST_SKIP() << "built without playback (URPLAN_RENDER=OFF)";
  if (std::system("command -v ffmpeg > /dev/null") != 0) GTEST_SKIP() << "ffmpeg not installed";
  testing::TempDir dir;
  InterruptPlayback(SIGTERM, {"--video", (dir.path() / "v.mp4").string()}, dir.path(), [&] {
    return fs::exists(dir.path() / ".v.mp4.partial.mp4") &&
           fs::file_size(dir.path() / ".v.mp4.partial.mp4") > 0;
  });
}

// Export interrupted at many moments: either no program or the whole, valid one, and never a
// temporary.
TEST(Interrupt, ExportLeavesAWholeProgramOrNone) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "x.script").string();
  int whole = 0, none = 0;
  for (int i = 0; i < 12; ++i) {
    fs::remove(out);
    CliProcess exp({"export", "--scene", kSeedScene, F().trajectory, "--out", out});
    std::this_thread::sleep_for(std::chrono::milliseconds(5 * i));
    exp.Signal(i % 2 ? SIGINT : SIGTERM);
    const auto r = exp.Wait();
    for (const std::string& name : Leftovers(dir.path())) EXPECT_EQ(name, "x.script");
    if (fs::exists(out)) {
      ++whole;  // the signal came after the rename
      EXPECT_EQ(RunCli({"verify", "--scene", kSeedScene, out}).exit_code, 0);
    } else {
      ++none;
      EXPECT_NE(r.exit_code, 0);
    }
  }
  EXPECT_GT(none, 0);  // the early signals stopped it
}

}  // namespace
}  // namespace urplan
