// The cache of compiled models (src/model/model_cache.h): a cached model is the compiled one, a
// warm load skips MuJoCo's compiler, broken entries are rebuilt, a changed file gives a new key,
// and the off switches and the CLI's `cache` commands.
#include "src/model/model_cache.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;
using testing::TempDir;

// A test binary run by hand (not by ctest, which sets URPLAN_CACHE_DIR for every test) keeps its
// compiled models in the build folder too, not in the user's cache.
const bool kCacheInBuildFolder = [] {
  const auto folder = std::filesystem::path(URPLAN_BINARY).parent_path() / "test_model_cache";
  setenv("URPLAN_CACHE_DIR", folder.c_str(), 0);
  return true;
}();

std::vector<std::string> SceneFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(SourcePath("mjcf/scenes"))) {
    if (entry.path().extension() == ".xml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

ModelPtr Compile(const std::string& path) {
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << path << ": " << error;
  return m;
}

std::string Mjb(const mjModel* m) {
  std::string bytes(static_cast<std::size_t>(mj_sizeModel(m)), '\0');
  mj_saveModel(m, nullptr, bytes.data(), static_cast<int>(bytes.size()));
  return bytes;
}

template <typename T>
std::vector<T> Array(const T* data, int count) {
  return std::vector<T>(data, data + count);
}

// The same model: sizes, the arrays urplan reads most, the names, and every byte of its MJB.
void ExpectSameModel(const mjModel* a, const mjModel* b, const std::string& what) {
  ASSERT_TRUE(a && b) << what;
  EXPECT_EQ(a->nq, b->nq) << what;
  EXPECT_EQ(a->nv, b->nv) << what;
  EXPECT_EQ(a->nbody, b->nbody) << what;
  EXPECT_EQ(a->njnt, b->njnt) << what;
  EXPECT_EQ(a->ngeom, b->ngeom) << what;
  EXPECT_EQ(a->nsite, b->nsite) << what;
  EXPECT_EQ(a->nmesh, b->nmesh) << what;
  EXPECT_EQ(a->nmeshvert, b->nmeshvert) << what;
  EXPECT_EQ(a->ntex, b->ntex) << what;
  EXPECT_EQ(a->nnames, b->nnames) << what;
  if (a->ngeom != b->ngeom || a->nbody != b->nbody || a->nnames != b->nnames) return;
  EXPECT_EQ(Array(a->geom_size, 3 * a->ngeom), Array(b->geom_size, 3 * b->ngeom)) << what;
  EXPECT_EQ(Array(a->geom_pos, 3 * a->ngeom), Array(b->geom_pos, 3 * b->ngeom)) << what;
  EXPECT_EQ(Array(a->geom_type, a->ngeom), Array(b->geom_type, b->ngeom)) << what;
  EXPECT_EQ(Array(a->body_pos, 3 * a->nbody), Array(b->body_pos, 3 * b->nbody)) << what;
  EXPECT_EQ(Array(a->body_quat, 4 * a->nbody), Array(b->body_quat, 4 * b->nbody)) << what;
  EXPECT_EQ(Array(a->jnt_range, 2 * a->njnt), Array(b->jnt_range, 2 * b->njnt)) << what;
  EXPECT_EQ(std::string(a->names, static_cast<std::size_t>(a->nnames)),
            std::string(b->names, static_cast<std::size_t>(b->nnames)))
      << what;
  EXPECT_TRUE(Mjb(a) == Mjb(b)) << what << ": the MJB bytes differ";
}

// A binary STL: a tetrahedron with legs of length `s` along the axes.
std::string Tetrahedron(float s) {
  const float v[4][3] = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string out(80, '\0');
  const std::uint32_t count = 4;
  out.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& face : faces) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), sizeof normal);
    for (const int k : face) out.append(reinterpret_cast<const char*>(v[k]), sizeof v[k]);
    out.append(2, '\0');
  }
  return out;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::size_t EntryCount(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) return 0;
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".mjb") ++n;
  }
  return n;
}

class ModelCache : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"URPLAN_CACHE_DIR", "URPLAN_NO_CACHE", "XDG_CONFIG_HOME"}) {
      const char* value = std::getenv(name);
      saved_.push_back({name, value ? std::optional<std::string>(value) : std::nullopt});
    }
    folder_ = dir_.path() / "cache";
    setenv("URPLAN_CACHE_DIR", folder_.c_str(), 1);
    // This test's own cache key (the user's is not touched).
    config_ = dir_.path() / "config";
    setenv("XDG_CONFIG_HOME", config_.c_str(), 1);
    unsetenv("URPLAN_NO_CACHE");
    SetModelCacheEnabled(true);
  }
  void TearDown() override {
    for (const auto& [name, value] : saved_) {
      if (value) {
        setenv(name.c_str(), value->c_str(), 1);
      } else {
        unsetenv(name.c_str());
      }
    }
    SetModelCacheEnabled(true);
  }

  // Loads through the cache and expects `outcome`.
  ModelPtr Load(const std::string& path, CacheOutcome outcome, CacheNote* note = nullptr) {
    CacheNote local;
    CacheNote& n = note ? *note : local;
    std::string error;
    ModelPtr m = LoadModelCached(path, &error, &n);
    EXPECT_EQ(CacheOutcomeName(n.outcome), std::string(CacheOutcomeName(outcome)))
        << path << ": " << n.message << error;
    return m;
  }

  // Cold (compiled, written), then a broken entry rebuilt with a note naming it.
  void ExpectRebuilt(const std::string& path, const std::string& reason,
                     void (*damage)(const std::string& entry)) {
    CacheNote cold;
    const ModelPtr first = Load(path, CacheOutcome::kMiss, &cold);
    ASSERT_FALSE(cold.entry.empty());
    damage(cold.entry);
    CacheNote rebuilt;
    ::testing::internal::CaptureStderr();
    const ModelPtr again = Load(path, CacheOutcome::kRebuilt, &rebuilt);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_THAT(err, ::testing::StartsWith("urplan: model cache: " + cold.entry + ": "));
    EXPECT_THAT(err, HasSubstr(reason));
    EXPECT_THAT(err, ::testing::EndsWith("; compiling " + path + "\n"));
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_THAT(rebuilt.message, HasSubstr(reason));
    const ModelPtr reference = Compile(path);
    ExpectSameModel(again.get(), reference.get(), path + " (rebuilt)");
    // The entry was rewritten: the next load is a hit.
    const ModelPtr warm = Load(path, CacheOutcome::kHit);
    ExpectSameModel(warm.get(), reference.get(), path + " (after the rebuild)");
  }

  TempDir dir_;
  std::filesystem::path folder_;
  std::filesystem::path config_;
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

TEST_F(ModelCache, ColdThenWarmGivesTheCompiledModelWithoutTheCompiler) {
  for (const std::string& path : SceneFiles()) {
    CacheNote cold, warm;
    const long before = ModelCacheCompileCount();
    const ModelPtr first = Load(path, CacheOutcome::kMiss, &cold);
    EXPECT_EQ(ModelCacheCompileCount(), before + 1) << path;
    EXPECT_EQ(cold.key.size(), 64u) << path;
    EXPECT_TRUE(std::filesystem::exists(cold.entry)) << cold.entry;
    EXPECT_EQ(std::filesystem::path(cold.entry).parent_path(), folder_);
    const ModelPtr second = Load(path, CacheOutcome::kHit, &warm);
    EXPECT_EQ(ModelCacheCompileCount(), before + 1) << path << ": the warm load compiled";
    EXPECT_EQ(warm.key, cold.key);
    EXPECT_TRUE(warm.message.empty()) << warm.message;
    const ModelPtr reference = Compile(path);
    ExpectSameModel(first.get(), reference.get(), path + " (cold)");
    ExpectSameModel(second.get(), reference.get(), path + " (warm)");
  }
  EXPECT_EQ(EntryCount(folder_), SceneFiles().size());
}

TEST_F(ModelCache, SceneLoadUsesTheCache) {
  const std::string path = SourcePath("mjcf/scenes/seed_workspace.xml");
  const auto cold = Scene::Load(path);
  const long before = ModelCacheCompileCount();
  const auto warm = Scene::Load(path);
  EXPECT_EQ(ModelCacheCompileCount(), before);
  ExpectSameModel(warm->model(), cold->model(), path);
  EXPECT_EQ(warm->collision_pairs().size(), cold->collision_pairs().size());
  EXPECT_EQ(warm->joint_names(), cold->joint_names());
}

TEST_F(ModelCache, MenagerieUr5e) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  const ModelPtr first = Load(path, CacheOutcome::kMiss);
  const ModelPtr second = Load(path, CacheOutcome::kHit);
  const ModelPtr reference = Compile(path);
  ExpectSameModel(first.get(), reference.get(), path + " (cold)");
  ExpectSameModel(second.get(), reference.get(), path + " (warm)");
}

TEST_F(ModelCache, TruncatedEntryIsRebuilt) {
  ExpectRebuilt(SourcePath("mjcf/scenes/shelf.xml"), "truncated entry", [](const std::string& e) {
    std::filesystem::resize_file(e, std::filesystem::file_size(e) - 100);
  });
}

TEST_F(ModelCache, EntryShorterThanItsHeaderIsRebuilt) {
  ExpectRebuilt(SourcePath("mjcf/scenes/shelf.xml"), "truncated entry (20 bytes",
                [](const std::string& e) { std::filesystem::resize_file(e, 20); });
}

TEST_F(ModelCache, CorruptPayloadByteIsRebuilt) {
  ExpectRebuilt(SourcePath("mjcf/scenes/window.xml"), "did not write, or damaged",
                [](const std::string& e) {
                  std::fstream f(e, std::ios::in | std::ios::out | std::ios::binary);
                  f.seekg(-7, std::ios::end);
                  char c = 0;
                  f.read(&c, 1);
                  c = static_cast<char>(c ^ 0x5a);
                  f.seekp(-7, std::ios::end);
                  f.write(&c, 1);
                });
}

TEST_F(ModelCache, WrongKeyInHeaderIsRebuilt) {
  ExpectRebuilt(SourcePath("mjcf/scenes/cluttered.xml"), "its header has another key",
                [](const std::string& e) {
                  std::fstream f(e, std::ios::in | std::ios::out | std::ios::binary);
                  f.seekp(12);  // the key's first digit, after the magic and format
                  f.write("x", 1);
                });
}

TEST_F(ModelCache, GarbageEntryIsRebuilt) {
  ExpectRebuilt(SourcePath("mjcf/scenes/pick_place.xml"), "bad magic",
                [](const std::string& e) { WriteBytes(e, std::string(4096, 'g')); });
}

TEST_F(ModelCache, FolderThatCannotBeMadeGivesANoteAndTheModel) {
  // A regular file where the folder's parent should be: no one, root included, can make it.
  const std::string blocker = dir_.Write("blocker", "not a folder");
  setenv("URPLAN_CACHE_DIR", (blocker + "/models").c_str(), 1);
  const std::string path = SourcePath("mjcf/scenes/seed_moved.xml");
  CacheNote note;
  ::testing::internal::CaptureStderr();
  const ModelPtr m = Load(path, CacheOutcome::kUncached, &note);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("urplan: model cache: cannot create the folder '" + blocker));
  EXPECT_THAT(err, HasSubstr("going on without the cache"));
  EXPECT_THAT(note.message, HasSubstr("going on without the cache"));
  ExpectSameModel(m.get(), Compile(path).get(), path);
}

TEST_F(ModelCache, UnwritableFolderGivesANoteAndTheModel) {
  if (geteuid() == 0) GTEST_SKIP() << "running as root, which writes into a 0500 folder";
  std::filesystem::create_directories(folder_);
  ASSERT_EQ(chmod(folder_.c_str(), 0500), 0);
  const std::string path = SourcePath("mjcf/scenes/window.xml");
  CacheNote note;
  ::testing::internal::CaptureStderr();
  const ModelPtr m = Load(path, CacheOutcome::kUncached, &note);
  const std::string err = ::testing::internal::GetCapturedStderr();
  chmod(folder_.c_str(), 0700);
  EXPECT_THAT(err, HasSubstr("urplan: model cache: cannot write '" + folder_.string()));
  EXPECT_THAT(note.message, HasSubstr("going on without the cache"));
  EXPECT_EQ(EntryCount(folder_), 0u);
  ExpectSameModel(m.get(), Compile(path).get(), path);
}

// Includes inside included files resolve relative to the main model's folder (MuJoCo 2.2.2),
// and a change of one gives a new key and the changed model.
TEST_F(ModelCache, ChangedIncludeGivesANewKey) {
  const std::string main =
      dir_.Write("scene/main.xml", "<mujoco><include file=\"parts/a.xml\"/></mujoco>");
  dir_.Write("scene/parts/a.xml",
             "<mujoco><worldbody><geom name=\"a\" size=\"0.1\"/></worldbody>"
             "<include file=\"b.xml\"/></mujoco>");
  const auto b = [&](double size) {
    dir_.Write("scene/b.xml", "<mujoco><worldbody><geom name=\"b\" size=\"" + std::to_string(size) +
                                  "\"/></worldbody></mujoco>");
  };
  b(0.2);
  CacheNote one, two;
  const ModelPtr first = Load(main, CacheOutcome::kMiss, &one);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->ngeom, 2);
  EXPECT_DOUBLE_EQ(first->geom_size[3], 0.2);
  EXPECT_EQ(Load(main, CacheOutcome::kHit)->geom_size[3], 0.2);
  b(0.3);
  const ModelPtr second = Load(main, CacheOutcome::kMiss, &two);
  ASSERT_TRUE(second);
  EXPECT_NE(two.key, one.key);
  EXPECT_TRUE(two.message.empty()) << two.message;
  EXPECT_DOUBLE_EQ(second->geom_size[3], 0.3);
  ExpectSameModel(second.get(), Compile(main).get(), main);
  EXPECT_EQ(EntryCount(folder_), 2u);
}

TEST_F(ModelCache, ChangedMeshGivesANewKey) {
  const std::string main = dir_.Write(
      "mesh/main.xml",
      "<mujoco><compiler meshdir=\"assets\"/>"
      "<asset><mesh name=\"m\" file=\"tet.stl\"/></asset>"
      "<worldbody><body><freejoint/><geom type=\"mesh\" mesh=\"m\"/></body></worldbody></mujoco>");
  // A file of that name beside the model, which MuJoCo does not read (meshdir says assets/).
  WriteBytes((dir_.path() / "mesh" / "tet.stl").string(), Tetrahedron(0.9f));
  std::filesystem::create_directories(dir_.path() / "mesh" / "assets");
  const std::string mesh = (dir_.path() / "mesh" / "assets" / "tet.stl").string();
  WriteBytes(mesh, Tetrahedron(0.1f));
  CacheNote one, two, three;
  const ModelPtr first = Load(main, CacheOutcome::kMiss, &one);
  ASSERT_TRUE(first);
  ExpectSameModel(first.get(), Compile(main).get(), main);
  WriteBytes((dir_.path() / "mesh" / "tet.stl").string(), Tetrahedron(0.7f));
  Load(main, CacheOutcome::kHit, &two);
  EXPECT_EQ(two.key, one.key) << "a file MuJoCo does not read changed the key";
  WriteBytes(mesh, Tetrahedron(0.2f));
  const ModelPtr second = Load(main, CacheOutcome::kMiss, &three);
  ASSERT_TRUE(second);
  EXPECT_NE(three.key, one.key);
  EXPECT_NE(Array(second->mesh_vert, 3 * second->nmeshvert),
            Array(first->mesh_vert, 3 * first->nmeshvert));
  ExpectSameModel(second.get(), Compile(main).get(), main);
}

TEST_F(ModelCache, UrdfMeshesAreFoundAsMuJoCoFindsThem) {
  // URDF: strippath is on (package://... is dropped) and <mujoco><compiler meshdir> places them.
  const std::string urdf =
      dir_.Write("urdf/arm.urdf",
                 "<robot name=\"r\"><mujoco><compiler meshdir=\"meshes\"/></mujoco>"
                 "<link name=\"base\"><collision><geometry>"
                 "<mesh filename=\"package://arm/meshes/tet.stl\"/></geometry></collision>"
                 "<inertial><mass value=\"1\"/>"
                 "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
                 "</link></robot>");
  std::filesystem::create_directories(dir_.path() / "urdf" / "meshes");
  const std::string mesh = (dir_.path() / "urdf" / "meshes" / "tet.stl").string();
  WriteBytes(mesh, Tetrahedron(0.1f));
  CacheNote one, two;
  const ModelPtr first = Load(urdf, CacheOutcome::kMiss, &one);
  ASSERT_TRUE(first);
  ExpectSameModel(Load(urdf, CacheOutcome::kHit).get(), Compile(urdf).get(), urdf);
  WriteBytes(mesh, Tetrahedron(0.3f));
  const ModelPtr second = Load(urdf, CacheOutcome::kMiss, &two);
  EXPECT_NE(two.key, one.key);
  ExpectSameModel(second.get(), Compile(urdf).get(), urdf);
}

TEST_F(ModelCache, TextureFilesFollowTexturedirAndStrippath) {
  // A texture's file names are found through texturedir, its folder part dropped with strippath.
  const std::string main =
      dir_.Write("tex/main.xml",
                 "<mujoco><compiler texturedir=\"textures\" strippath=\"true\"/>"
                 "<asset><texture name=\"t\" type=\"cube\" fileright=\"x/a.png\"/></asset>"
                 "</mujoco>");
  const ModelSource source = ReadModelSource(main);
  ASSERT_EQ(source.files.size(), 2u);
  EXPECT_TRUE(source.files[1].missing);
  EXPECT_THAT(source.files[1].path, ::testing::EndsWith("tex/textures/a.png"))
      << "the texture was looked for elsewhere";
  EXPECT_EQ(source.files[1].role, "texture.fileright");
}

TEST_F(ModelCache, MissingReferencedFileIsMuJoCosToReport) {
  const std::string main =
      dir_.Write("missing/main.xml",
                 "<mujoco><asset><mesh name=\"m\" file=\"absent.stl\"/></asset>"
                 "<worldbody><geom type=\"mesh\" mesh=\"m\"/></worldbody></mujoco>");
  CacheNote note;
  std::string error;
  const long before = ModelCacheCompileCount();
  const ModelPtr m = LoadModelCached(main, &error, &note);
  EXPECT_FALSE(m);
  EXPECT_EQ(note.outcome, CacheOutcome::kFailed);
  EXPECT_THAT(error, HasSubstr("absent.stl"));  // MuJoCo's own message
  EXPECT_EQ(ModelCacheCompileCount(), before + 1);
  EXPECT_EQ(EntryCount(folder_), 0u);
}

TEST_F(ModelCache, ModelMuJoCoRejectsIsNotCached) {
  const std::string main = dir_.Write("bad.xml", "<mujoco><worldbody><geom/></worldbody>");
  std::string error;
  CacheNote note;
  EXPECT_FALSE(LoadModelCached(main, &error, &note));
  EXPECT_EQ(note.outcome, CacheOutcome::kFailed);
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(EntryCount(folder_), 0u);
}

TEST_F(ModelCache, OffSwitchesWriteNothing) {
  const std::string path = SourcePath("mjcf/scenes/shelf.xml");
  SetModelCacheEnabled(false);
  EXPECT_FALSE(ModelCacheEnabled());
  ExpectSameModel(Load(path, CacheOutcome::kOff).get(), Compile(path).get(), path);
  SetModelCacheEnabled(true);
  setenv("URPLAN_NO_CACHE", "1", 1);
  EXPECT_FALSE(ModelCacheEnabled());
  Load(path, CacheOutcome::kOff);
  EXPECT_EQ(EntryCount(folder_), 0u);
  setenv("URPLAN_NO_CACHE", "0", 1);
  EXPECT_TRUE(ModelCacheEnabled());
  Load(path, CacheOutcome::kMiss);
  EXPECT_EQ(EntryCount(folder_), 1u);
}

TEST_F(ModelCache, FolderFollowsTheEnvironment) {
  EXPECT_EQ(ModelCacheFolder(), folder_.string());
  unsetenv("URPLAN_CACHE_DIR");
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const std::optional<std::string> saved_xdg = xdg ? std::optional<std::string>(xdg) : std::nullopt;
  const std::optional<std::string> saved_home =
      home ? std::optional<std::string>(home) : std::nullopt;
  setenv("XDG_CACHE_HOME", "/x/cache", 1);
  setenv("HOME", "/home/someone", 1);
  EXPECT_EQ(ModelCacheFolder(), "/x/cache/urplan/models");
  setenv("XDG_CACHE_HOME", "relative/cache", 1);  // not absolute: ignored, as the spec says
  EXPECT_EQ(ModelCacheFolder(), "/home/someone/.cache/urplan/models");
  unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(ModelCacheFolder(), "/home/someone/.cache/urplan/models");
  saved_xdg ? setenv("XDG_CACHE_HOME", saved_xdg->c_str(), 1) : unsetenv("XDG_CACHE_HOME");
  saved_home ? setenv("HOME", saved_home->c_str(), 1) : unsetenv("HOME");
}

TEST_F(ModelCache, ClearRemovesOnlyEntries) {
  Load(SourcePath("mjcf/scenes/shelf.xml"), CacheOutcome::kMiss);
  Load(SourcePath("mjcf/scenes/window.xml"), CacheOutcome::kMiss);
  const auto other = folder_ / "notes.txt";
  WriteBytes(other.string(), "not the cache's");
  const auto temporary = folder_ / ("." + std::string(64, 'a') + ".mjb.tmp.Ab12Cd");
  WriteBytes(temporary.string(), "left by a writer that was killed");
  EXPECT_EQ(ClearModelCache(folder_.string()), 2);
  EXPECT_EQ(EntryCount(folder_), 0u);
  EXPECT_TRUE(std::filesystem::exists(other));
  EXPECT_FALSE(std::filesystem::exists(temporary));
  EXPECT_EQ(ClearModelCache((folder_ / "absent").string()), 0);
}

TEST_F(ModelCache, CliCacheCommandsAndNoCache) {
  const std::string scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  const std::vector<std::string> fk = {"fk", "--scene", scene, "--q", "0,0,0,0,0,0"};
  const auto with = [&](std::vector<std::string> before, std::vector<std::string> after) {
    std::vector<std::string> args = before;
    args.insert(args.end(), fk.begin(), fk.end());
    args.insert(args.end(), after.begin(), after.end());
    return RunCli(args);
  };
  const auto path = RunCli({"cache", "path"});
  EXPECT_EQ(path.exit_code, 0) << path.err;
  EXPECT_EQ(path.out, folder_.string() + "\n");

  const auto plain = with({"--no-cache"}, {});
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  const auto after = with({}, {"--no-cache"});
  EXPECT_EQ(after.exit_code, 0) << after.err;
  EXPECT_EQ(after.out, plain.out);
  setenv("URPLAN_NO_CACHE", "1", 1);
  const auto env = with({}, {});
  unsetenv("URPLAN_NO_CACHE");
  EXPECT_EQ(env.exit_code, 0) << env.err;
  EXPECT_EQ(EntryCount(folder_), 0u) << "--no-cache or URPLAN_NO_CACHE wrote an entry";

  const auto cold = with({}, {});
  const auto warm = with({}, {});
  EXPECT_EQ(cold.exit_code, 0) << cold.err;
  EXPECT_EQ(cold.out, plain.out);
  EXPECT_EQ(warm.out, plain.out);
  EXPECT_EQ(warm.err, "");
  ASSERT_EQ(EntryCount(folder_), 1u);

  // A corrupt entry: a note on stderr, the same answer, and the entry rewritten.
  const auto entry = std::filesystem::directory_iterator(folder_)->path();
  std::filesystem::resize_file(entry, 1000);
  const auto rebuilt = with({}, {});
  EXPECT_EQ(rebuilt.exit_code, 0) << rebuilt.err;
  EXPECT_EQ(rebuilt.out, plain.out);
  EXPECT_THAT(rebuilt.err,
              HasSubstr("urplan: model cache: " + entry.string() + ": truncated entry ("));
  EXPECT_THAT(rebuilt.err, HasSubstr(" payload bytes, its header says "));
  EXPECT_THAT(rebuilt.err, HasSubstr("; compiling " + scene));
  EXPECT_GT(std::filesystem::file_size(entry), 1000u);

  const auto clear = RunCli({"cache", "clear"});
  EXPECT_EQ(clear.exit_code, 0) << clear.err;
  EXPECT_EQ(clear.out, "removed 1 entry from " + folder_.string() + "\n");
  EXPECT_EQ(EntryCount(folder_), 0u);
  const auto again = RunCli({"cache", "clear"});
  EXPECT_EQ(again.out, "removed 0 entries from " + folder_.string() + "\n");

  const auto bare = RunCli({"cache"});
  EXPECT_EQ(bare.exit_code, 2);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// Issue 35: one model identity from the files to the robot, and a cache nobody else can feed.
class ModelIdentityTest : public ModelCache {
 protected:
  // A model whose wall is in an included file.
  std::string Walled(double wall_x) {
    dir_.Write("walled/wall.xml", "<mujoco><worldbody><geom name=\"wall\" type=\"box\" pos=\"" +
                                      std::to_string(wall_x) +
                                      " 0 0\" size=\"0.1 0.1 0.1\"/></worldbody></mujoco>");
    return dir_.Write("walled/main.xml",
                      "<mujoco><include file=\"wall.xml\"/><worldbody><body name=\"b\"><joint "
                      "type=\"hinge\"/><geom type=\"sphere\" size=\"0.05\"/></body></worldbody>"
                      "</mujoco>");
  }
  static double WallX(const mjModel* m) {
    return m->geom_pos[3 * mj_name2id(m, mjOBJ_GEOM, "wall")];
  }
};

TEST_F(ModelIdentityTest, TheModelIsCompiledFromTheBytesItsIdentityHashed) {
  const std::string main = Walled(1.0);
  const ModelSource source = ReadModelSource(main);
  ASSERT_FALSE(source.identity.empty());
  ASSERT_EQ(source.files.size(), 2u);
  EXPECT_EQ(source.files[1].role, "include");
  EXPECT_EQ(source.files[1].name, "wall.xml");
  // The included wall moves after the files were read: what is compiled is what was read.
  Walled(0.3);
  std::string error;
  const ModelPtr compiled = CompileModelSource(main, source, &error);
  ASSERT_TRUE(compiled) << error;
  EXPECT_EQ(WallX(compiled.get()), 1.0);
  // Read again, the identity and the model are the new files'.
  const ModelSource now = ReadModelSource(main);
  EXPECT_NE(now.identity, source.identity);
  CacheNote note;
  ModelIdentity identity;
  const ModelPtr loaded = LoadModelCached(main, &error, &note, &identity);
  ASSERT_TRUE(loaded) << error;
  EXPECT_EQ(WallX(loaded.get()), 0.3);
  EXPECT_EQ(identity.sha256, now.identity);
  EXPECT_EQ(note.key, ModelCacheKey(now));
  // Every file is in the VFS: with the files gone from disk, the bytes still compile.
  std::filesystem::remove(dir_.path() / "walled/wall.xml");
  const ModelPtr from_memory = CompileModelSource(main, now, &error);
  ASSERT_TRUE(from_memory) << error;
  EXPECT_EQ(WallX(from_memory.get()), 0.3);
}

TEST_F(ModelIdentityTest, TheIdentityIsTheFilesNotTheirFolder) {
  const std::string main = Walled(1.0);
  const std::string here = ReadModelSource(main).identity;
  const std::string copy = dir_.Write("elsewhere/main.xml", testing::ReadFile(main));
  dir_.Write("elsewhere/wall.xml", testing::ReadFile((dir_.path() / "walled/wall.xml").string()));
  EXPECT_EQ(ReadModelSource(copy).identity, here);
  dir_.Write("elsewhere/wall.xml", "<mujoco/>");
  EXPECT_NE(ReadModelSource(copy).identity, here);
}

TEST_F(ModelIdentityTest, AnEntryAnotherUsersUrplanWroteIsRebuilt) {
  const std::string main = Walled(1.0);
  // Another user (another cache key) writes the entry into this folder.
  setenv("XDG_CONFIG_HOME", (dir_.path() / "other_user").c_str(), 1);
  Load(main, CacheOutcome::kMiss);
  setenv("XDG_CONFIG_HOME", config_.c_str(), 1);
  CacheNote note;
  ::testing::internal::CaptureStderr();
  const ModelPtr m = Load(main, CacheOutcome::kRebuilt, &note);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("did not write"));
  ASSERT_TRUE(m);
  EXPECT_EQ(WallX(m.get()), 1.0);
  // This user's key was made private on first use.
  struct stat info;
  ASSERT_EQ(stat((config_ / "urplan" / "cache.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  EXPECT_EQ(info.st_size, 32);
  Load(main, CacheOutcome::kHit);
}

TEST_F(ModelIdentityTest, AFolderOthersMayWriteIsNotUsed) {
  const std::string main = Walled(1.0);
  Load(main, CacheOutcome::kMiss);
  ASSERT_EQ(chmod(folder_.c_str(), 0775), 0);
  CacheNote note;
  ::testing::internal::CaptureStderr();
  Load(main, CacheOutcome::kUncached, &note);
  ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(note.message, HasSubstr("group or others may write it (mode 0775)"));
  EXPECT_THAT(note.message, HasSubstr("another user could write its entries"));
  ASSERT_EQ(chmod(folder_.c_str(), 0700), 0);
  Load(main, CacheOutcome::kHit);
  // A folder above it that others may write (and not sticky) is as bad.
  ASSERT_EQ(chmod(dir_.path().c_str(), 0777), 0);
  CacheNote above;
  ::testing::internal::CaptureStderr();
  Load(main, CacheOutcome::kUncached, &above);
  ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(above.message, HasSubstr("above it may be written by group or others"));
  ASSERT_EQ(chmod(dir_.path().c_str(), 01777), 0);  // sticky, as /tmp: trusted
  Load(main, CacheOutcome::kHit);
  ASSERT_EQ(chmod(dir_.path().c_str(), 0700), 0);
  // A key others may read is not a secret.
  ASSERT_EQ(chmod((config_ / "urplan" / "cache.key").c_str(), 0644), 0);
  CacheNote key;
  ::testing::internal::CaptureStderr();
  Load(main, CacheOutcome::kUncached, &key);
  ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(key.message, HasSubstr("may be read or written by others"));
  // Owned by another user (only root can make one here).
  if (geteuid() == 0) {
    ASSERT_EQ(chmod((config_ / "urplan" / "cache.key").c_str(), 0600), 0);
    ASSERT_EQ(chown(folder_.c_str(), 4242, 4242), 0);
    CacheNote theirs;
    ::testing::internal::CaptureStderr();
    Load(main, CacheOutcome::kUncached, &theirs);
    ::testing::internal::GetCapturedStderr();
    EXPECT_THAT(theirs.message, HasSubstr("belongs to another user (uid 4242)"));
  }
}

}  // namespace
}  // namespace urplan
