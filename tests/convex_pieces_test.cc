// Convex pieces of collision meshes (issue 37): the union of the pieces contains the mesh (every
// vertex and sampled surface points), the pieces fit it more tightly than its hull, a mesh that
// cannot be decomposed is named and kept, and `urplan model decompose` writes a model whose
// compiled pieces contain each original mesh where MuJoCo places it.
#include "src/edit/convex_pieces.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "src/edit/decompose_model.h"
#include "src/edit/mjcf_file.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using Vec = Eigen::Vector3d;

// How far outside the union of the hulls a point is (<= 0: inside one).
double OutsideUnion(const std::vector<ConvexHull>& pieces, const Vec& p) {
  double best = INFINITY;
  for (const ConvexHull& h : pieces) best = std::min(best, h.Excess(p));
  return best;
}

// The largest excess over each triangle's corners, edge midpoints, centroid and random points.
double WorstOutside(const TriangleMesh& mesh, const std::vector<ConvexHull>& pieces) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = -INFINITY;
  for (const auto& f : mesh.faces) {
    const Vec &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    std::vector<Vec> points = {a, b, c, (a + b) / 2, (b + c) / 2, (c + a) / 2, (a + b + c) / 3};
    for (int k = 0; k < 4; ++k) {
      double s = u(rng), t = u(rng);
      if (s + t > 1) s = 1 - s, t = 1 - t;
      points.push_back(a + s * (b - a) + t * (c - a));
    }
    for (const Vec& p : points) worst = std::max(worst, OutsideUnion(pieces, p));
  }
  return worst;
}

// An L-shaped prism: the L (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) in x, y, `h` tall; volume 3 h, its
// hull's 3.5 h.
TriangleMesh LPrism(double h) {
  const double xy[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  TriangleMesh m;
  for (double z : {0.0, h}) {
    for (const auto& p : xy) m.vertices.emplace_back(p[0], p[1], z);
  }
  // Caps fanned from the reflex corner 3 (bottom facing down, top up), then the sides.
  const int fan[4][2] = {{4, 5}, {5, 0}, {0, 1}, {1, 2}};
  for (const auto& f : fan) {
    m.faces.push_back({3, f[1], f[0]});
    m.faces.push_back({9, 6 + f[0], 6 + f[1]});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.faces.push_back({i, j, 6 + j});
    m.faces.push_back({i, 6 + j, 6 + i});
  }
  return m;
}

TEST(ConvexPieces, AnLShapeIsCutIntoPiecesThatContainItAndFitIt) {
  const TriangleMesh mesh = LPrism(0.5);
  const Decomposition d = DecomposeMesh(mesh);
  ASSERT_TRUE(d.problem.empty()) << d.problem;
  EXPECT_NEAR(d.mesh_volume, 1.5, 1e-12);
  EXPECT_NEAR(d.hull_volume, 1.75, 1e-12);
  ASSERT_GE(d.pieces.size(), 2u);
  EXPECT_LE(d.pieces.size(), 8u);
  double volume = 0;
  for (const ConvexHull& p : d.pieces) volume += p.volume;
  EXPECT_LT(volume, 1.5 * 1.02);  // the L exactly, or nearly: two boxes
  EXPECT_GE(volume, 1.5 - 1e-9);  // a union that contains the L cannot be smaller
  EXPECT_LE(WorstOutside(mesh, d.pieces), 1e-12);
  // A limit of one piece is the hull.
  DecomposeOptions one;
  one.max_pieces = 1;
  const Decomposition hull = DecomposeMesh(mesh, one);
  ASSERT_EQ(hull.pieces.size(), 1u);
  EXPECT_NEAR(hull.pieces[0].volume, 1.75, 1e-12);
}

TEST(ConvexPieces, AFlatOpenOrBrokenMeshIsNamedNotDecomposed) {
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  flat.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};  // a tetrahedron of no height
  EXPECT_THAT(DecomposeMesh(flat).problem, HasSubstr("spans no volume"));
  TriangleMesh open = LPrism(1.0);
  open.faces.pop_back();
  const Decomposition d = DecomposeMesh(open);
  EXPECT_THAT(d.problem, HasSubstr("open (3 edges"));
  EXPECT_TRUE(d.pieces.empty());
  TriangleMesh broken = LPrism(1.0);
  broken.faces[0][1] = 99;
  EXPECT_THAT(DecomposeMesh(broken).problem, HasSubstr("names vertex 99 of 12"));
}

// A scene with an L-shaped mesh link on a hinge (the L of LPrism at a tenth of its size, its
// geom turned 30 degrees about z) and a ball in the L's notch: inside the hull, clear of the L.
std::string NotchScene(const std::string& mesh_file) {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const double x = 0.16, y = 0.16;  // in the notch (0.1..0.2)^2, 0.014 m past the hull's face
  const std::string ball = Numbers({c * x - s * y + 0.01, s * x + c * y + 0.02, 0.525});
  return "<mujoco model=\"notch\">\n"
         "  <asset>\n    <mesh name=\"ell\" file=\"" +
         mesh_file +
         "\" scale=\"0.1 0.1 0.1\"/>\n  </asset>\n"
         "  <worldbody>\n"
         "    <body name=\"link\" pos=\"0 0 0.5\">\n"
         "      <joint name=\"hinge\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" "
         "range=\"-1 1\"/>\n"
         "      <geom name=\"ell_geom\" type=\"mesh\" mesh=\"ell\" pos=\"0.01 0.02 0\" "
         "euler=\"0 0 30\" margin=\"0.001\"/>\n"
         "    </body>\n"
         "    <geom name=\"ball\" type=\"sphere\" size=\"0.02\" pos=\"" +
         ball +
         "\"/>\n"
         "  </worldbody>\n</mujoco>\n";
}

// How many contacts MuJoCo finds in the model at its reference configuration.
int Contacts(const std::string& path) {
  char error[1000] = "";
  const ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << error;
  if (!m) return -1;
  const DataPtr d = MakeData(m.get());
  mj_forward(m.get(), d.get());
  return d->ncon;
}

std::string Stl(const TriangleMesh& mesh) {
  std::string out(80, '\0');
  const std::uint32_t n = static_cast<std::uint32_t>(mesh.faces.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : mesh.faces) {
    out.append(12, '\0');
    for (const int k : f) {
      const float v[3] = {static_cast<float>(mesh.vertices[k].x()),
                          static_cast<float>(mesh.vertices[k].y()),
                          static_cast<float>(mesh.vertices[k].z())};
      out.append(reinterpret_cast<const char*>(v), 12);
    }
    out.append(2, '\0');
  }
  return out;
}

// World-frame vertices of a mesh geom where MuJoCo placed it.
std::vector<Vec> WorldVertices(const mjModel* m, const mjData* d, int g) {
  std::vector<Vec> out;
  const int mesh = m->geom_dataid[g];
  for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) {
    const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + i);
    Vec w;
    for (int r = 0; r < 3; ++r) {
      w[r] = d->geom_xpos[3 * g + r];
      for (int c = 0; c < 3; ++c) w[r] += d->geom_xmat[9 * g + 3 * r + c] * v[c];
    }
    out.push_back(w);
  }
  return out;
}

// Every collision mesh geom's vertices, as compiled, lie inside the compiled pieces of its body
// (to MuJoCo's float precision); returns how many originals were checked.
int CheckCompiledContainment(const std::string& original, const std::string& decomposed) {
  char error[1000] = "";
  const ModelPtr a(mj_loadXML(original.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(a) << error;
  const ModelPtr b(mj_loadXML(decomposed.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(b) << error;
  if (!a || !b) return 0;
  const DataPtr da = MakeData(a.get()), db = MakeData(b.get());
  mj_kinematics(a.get(), da.get());
  mj_kinematics(b.get(), db.get());
  int checked = 0;
  for (int g = 0; g < a->ngeom; ++g) {
    if (a->geom_type[g] != mjGEOM_MESH || (!a->geom_contype[g] && !a->geom_conaffinity[g]))
      continue;
    const std::string body = mj_id2name(a.get(), mjOBJ_BODY, a->geom_bodyid[g])
                                 ? mj_id2name(a.get(), mjOBJ_BODY, a->geom_bodyid[g])
                                 : "";
    const int bb = body.empty() ? 0 : mj_name2id(b.get(), mjOBJ_BODY, body.c_str());
    std::vector<ConvexHull> pieces;
    for (int h = 0; h < b->ngeom; ++h) {
      if (b->geom_bodyid[h] != bb || b->geom_type[h] != mjGEOM_MESH) continue;
      if (!b->geom_contype[h] && !b->geom_conaffinity[h]) continue;
      const auto hull = HullOf(WorldVertices(b.get(), db.get(), h));
      if (hull) pieces.push_back(*hull);
    }
    double worst = -INFINITY;
    for (const Vec& p : WorldVertices(a.get(), da.get(), g)) {
      worst = std::max(worst, OutsideUnion(pieces, p));
    }
    EXPECT_LE(worst, 1e-6) << "body " << body;
    ++checked;
  }
  return checked;
}

TEST(ConvexPieces, ModelDecomposeWritesPiecesThatFreeTheNotch) {
  testing::TempDir dir;
  dir.Write("meshes/ell.stl", Stl(LPrism(0.5)));
  const std::string scene = dir.Write("scene.xml", NotchScene("meshes/ell.stl"));
  // The ball sits in the notch: MuJoCo's hull of the L touches it; the pieces, like the L, do not.
  EXPECT_GT(Contacts(scene), 0);
  const std::string out = (dir.path() / "out/pieces.xml").string();
  std::filesystem::create_directories(dir.path() / "out");
  const auto r = RunCli({"model", "decompose", scene, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("mesh 'ell' of body 'link': 2 convex pieces, 1.00x its volume "
                               "(its hull: 1.17x)"));
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["meshes"].size(), 1u);
  EXPECT_EQ(doc["meshes"][0]["pieces"], 2);
  EXPECT_EQ(CheckCompiledContainment(scene, out), 1);
  EXPECT_EQ(Contacts(out), 0);
  const std::string text = testing::ReadFile(out);
  EXPECT_THAT(text, HasSubstr("file=\"../meshes/ell.stl\""));  // paths rewritten for its folder
  EXPECT_THAT(text, HasSubstr("name=\"ell_geom_piece0\""));
  EXPECT_THAT(text, HasSubstr("margin=\"0.001\""));  // the contact attributes copied
  // At a limit of one piece the hull is kept, and the note says it was the limit.
  const auto one = RunCli({"model", "decompose", scene, "--out", out, "--max-pieces", "1"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_THAT(one.err, HasSubstr("mesh 'ell' of body 'link': its hull is 1.17x its volume; kept "
                                 "as its hull (the limit of 1 piece: more would fit it more "
                                 "tightly)"));
  // Bad input: a URDF, an unknown option, a model that does not compile; nothing written.
  const std::string bad = (dir.path() / "out/bad.xml").string();
  EXPECT_EQ(RunCli({"model", "decompose", scene, "--out", bad, "--max-pieces", "0"}).exit_code, 2);
  const std::string broken = dir.Write("broken.xml",
                                       "<mujoco><worldbody><geom type=\"mesh\" "
                                       "mesh=\"none\"/></worldbody></mujoco>");
  const auto b = RunCli({"model", "decompose", broken, "--out", bad});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.err, HasSubstr("none"));
  EXPECT_FALSE(std::filesystem::exists(bad));
}

// The shared UR5 with its Robotiq gripper: every collision mesh as URDF import decomposes it
// contains the mesh, and the compiled scene's pieces contain each link where MuJoCo places it.
TEST(ConvexPiecesShared, EveryMeshOfTheMoveItRobotIsContainedByItsPieces) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models/ur5_robotiq85 is absent";
  testing::TempDir dir;
  const std::string hulls = (dir.path() / "hulls.xml").string();
  const std::string pieces = (dir.path() / "pieces.xml").string();
  ASSERT_EQ(RunCli({"scene", "new", "--robot", urdf, "--hulls", "--out", hulls}).exit_code, 0);
  const auto r = RunCli({"scene", "new", "--robot", urdf, "--out", pieces});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("mesh 'forearm' of body 'forearm_link': "));
  EXPECT_THAT(r.err, HasSubstr("kept as its convex hull: it is open"));  // the FT sensor's STL
  // Each mesh against its own pieces, in the mesh's frame.
  char error[1000] = "";
  const ModelPtr m(mj_loadXML(hulls.c_str(), nullptr, error, sizeof error));
  ASSERT_TRUE(m) << error;
  int decomposed = 0;
  for (int k = 0; k < m->nmesh; ++k) {
    TriangleMesh mesh;
    for (int i = 0; i < m->mesh_vertnum[k]; ++i) {
      const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[k] + i);
      mesh.vertices.emplace_back(v[0], v[1], v[2]);
    }
    for (int i = 0; i < m->mesh_facenum[k]; ++i) {
      const int* f = m->mesh_face + 3 * (m->mesh_faceadr[k] + i);
      mesh.faces.push_back({f[0], f[1], f[2]});
    }
    const Decomposition d = DecomposeMesh(mesh);
    if (!d.problem.empty()) continue;
    EXPECT_LE(WorstOutside(mesh, d.pieces), 1e-9) << mj_id2name(m.get(), mjOBJ_MESH, k);
    double volume = 0;
    for (const ConvexHull& p : d.pieces) volume += p.volume;
    EXPECT_LE(volume, d.hull_volume * (1 + 1e-9)) << mj_id2name(m.get(), mjOBJ_MESH, k);
    decomposed += d.pieces.size() > 1;
  }
  EXPECT_GE(decomposed, 4);
  EXPECT_GE(CheckCompiledContainment(hulls, pieces), 10);
}

// The class of MotionBenchMaker problems refused for the stock UR5's forearm hull swallowing the
// folded wrist (13 % of them): such a start is refused on the hull, naming it and the command;
// decomposed (by scene new, or model decompose of the hull scene), it is valid, plans and
// verifies.
TEST(ConvexPiecesShared, AStartTheForearmHullSwallowsIsValidOnItsPieces) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models/ur5_robotiq85 is absent";
  const std::string srdf = testing::SharedModel("ur5_robotiq85/ur5.srdf");
  testing::TempDir dir;
  const std::string hulls = (dir.path() / "hulls.xml").string();
  const std::string pieces = (dir.path() / "pieces.xml").string();
  const std::string cut = (dir.path() / "cut.xml").string();
  ASSERT_EQ(RunCli({"scene", "new", "--robot", urdf, "--srdf", srdf, "--hulls", "--out", hulls})
                .exit_code,
            0);
  ASSERT_EQ(RunCli({"scene", "new", "--robot", urdf, "--srdf", srdf, "--out", pieces}).exit_code,
            0);
  ASSERT_EQ(RunCli({"model", "decompose", hulls, "--out", cut}).exit_code, 0);
  const std::string folded = "0,-90,102,120.9,-24.2,0", home = "0,-90,90,-90,-90,0";
  const std::string path = (dir.path() / "path.json").string();
  auto r =
      RunCli({"plan", "--scene", hulls, "--start", folded, "--goal", home, "--deg", "--out", path});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("start is in collision: forearm_link_collision vs "
                               "wrist_2_link_collision"));
  EXPECT_THAT(r.err, HasSubstr("the contact is with the convex hull of mesh 'forearm'"));
  EXPECT_THAT(r.err, HasSubstr("urplan model decompose"));
  EXPECT_FALSE(std::filesystem::exists(path));
  for (const std::string& scene : {pieces, cut}) {
    EXPECT_EQ(RunCli({"check", "--scene", scene, "--q", folded, "--deg"}).exit_code, 0) << scene;
    r = RunCli(
        {"plan", "--scene", scene, "--start", folded, "--goal", home, "--deg", "--out", path});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = RunCli({"verify", path, "--scene", scene});
    EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  }
}

}  // namespace
}  // namespace urplan
