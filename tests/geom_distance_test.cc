// urplan's distance bounds (src/core/geom_distance.h) against an independent reference
// (tests/distance_reference.h: alternating exact projections) on random pairs of every pair of
// geom types MuJoCo collides: never above the true distance, and tight. Also the cases that broke
// MuJoCo's narrow phase at a margin: exactly parallel capsules, capsule beside a box face.
#include "src/core/geom_distance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "src/model/mujoco_handlers.h"
#include "src/model/mujoco_ptr.h"
#include "tests/distance_reference.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using Eigen::Vector3d;
using testing::ReferenceDistance;
using testing::ReferenceShape;

// Random pairs per pair of types (URPLAN_DISTANCE_PAIRS overrides).
int PairsPerCombination() { return testing::CaseCount("URPLAN_DISTANCE_PAIRS", 100000, 1000); }

// A model with several geoms of every type, meshes given as random convex point clouds.
class Shapes {
 public:
  explicit Shapes(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> size(0.02, 0.25), unit(-1.0, 1.0);
    std::ostringstream xml;
    xml << "<mujoco><asset>";
    for (int k = 0; k < 3; ++k) {
      xml << "<mesh name=\"m" << k << "\" vertex=\"";
      const Vector3d scale(size(rng), size(rng), size(rng));
      for (int v = 0; v < 8 + 4 * k; ++v) {
        const Vector3d p = Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
        xml << " " << scale.x() * p.x() << " " << scale.y() * p.y() << " " << scale.z() * p.z();
      }
      xml << "\"/>";
    }
    xml << "</asset><worldbody><geom type=\"plane\" size=\"1 1 0.1\"/>";
    for (int k = 0; k < 3; ++k) {
      xml << "<geom type=\"sphere\" size=\"" << size(rng) << "\"/>";
      xml << "<geom type=\"capsule\" size=\"" << size(rng) << " " << size(rng) << "\"/>";
      xml << "<geom type=\"ellipsoid\" size=\"" << size(rng) << " " << size(rng) << " " << size(rng)
          << "\"/>";
      xml << "<geom type=\"cylinder\" size=\"" << size(rng) << " " << size(rng) << "\"/>";
      xml << "<geom type=\"box\" size=\"" << size(rng) << " " << size(rng) << " " << size(rng)
          << "\"/>";
      xml << "<geom type=\"mesh\" mesh=\"m" << k << "\"/>";
    }
    xml << "</worldbody></mujoco>";
    InstallMujocoHandlers();
    const std::string path = dir_.Write("shapes.xml", xml.str());
    char error[512] = "";
    model_.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
    if (!model_) throw std::runtime_error(error);
    const mjModel* m = model_.get();
    for (int g = 0; g < m->ngeom; ++g) {
      by_type_[m->geom_type[g]].push_back(ShapeOf(m, g));
      ids_[m->geom_type[g]].push_back(g);
    }
  }
  const std::vector<GeomShape>& of(int type) const { return by_type_.at(type); }
  // The model's geom for of(type)[k].
  int geom(int type, int k) const { return ids_.at(type)[k]; }
  const mjModel* model() const { return model_.get(); }

 private:
  testing::TempDir dir_;
  ModelPtr model_;
  std::map<int, std::vector<GeomShape>> by_type_;
  std::map<int, std::vector<int>> ids_;
};

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

PlacedShape Place(const GeomShape& shape, const Vector3d& pos, const Eigen::Matrix3d& rot) {
  PlacedShape p;
  p.shape = &shape;
  p.pos = pos;
  p.rot = rot;
  return p;
}

struct Tally {
  int pairs = 0, separated = 0;
  double worst_excess = -1e9;  // max(lower - reference): must stay <= 0
  double worst_gap = 0;        // max(reference - lower) among separated pairs
};

// lower <= reference (+1e-9: the reference's own rounding), and within 1 mm or 2 % of it. The
// tightness is of the distance (a negative bound, a depth, counts as 0): alternating projections
// creep towards 0 for shapes that barely overlap, so the reference may say 1e-5 there.
void Check(const PlacedShape& a, const PlacedShape& b, Tally* t) {
  const double lower = ShapeDistance(a, b, 10.0).lower;
  const double reference = ReferenceDistance(ReferenceShape(a), ReferenceShape(b));
  ++t->pairs;
  t->worst_excess = std::max(t->worst_excess, lower - reference);
  ASSERT_LE(lower, reference + 1e-9) << "the bound is above the distance";
  if (reference > 1e-6) {
    ++t->separated;
    const double gap = reference - std::max(lower, 0.0);
    t->worst_gap = std::max(t->worst_gap, gap);
    ASSERT_LE(gap, std::max(1e-3, 0.02 * reference)) << "the bound is loose";
  }
}

const int kConvexTypes[] = {mjGEOM_SPHERE,   mjGEOM_CAPSULE, mjGEOM_ELLIPSOID,
                            mjGEOM_CYLINDER, mjGEOM_BOX,     mjGEOM_MESH};

class GeomDistance : public ::testing::TestWithParam<int> {};

// Every convex type against every other (and itself), in random poses at random distances,
// many of them touching or overlapping; and each against a plane.
TEST_P(GeomDistance, SoundAndTightAgainstEveryType) {
  const int t1 = GetParam();
  const Shapes shapes(100 + t1);
  std::mt19937_64 rng(t1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), reach(0.0, 0.7);
  const int n = PairsPerCombination();
  for (int t2 : kConvexTypes) {
    if (t2 < t1) continue;
    Tally tally;
    for (int i = 0; i < n && !HasFatalFailure(); ++i) {
      const GeomShape& s1 = shapes.of(t1)[i % 3];
      const GeomShape& s2 = shapes.of(t2)[(i / 3) % 3];
      const Vector3d offset = Vector3d(unit(rng), unit(rng), unit(rng)).normalized() * reach(rng);
      Check(Place(s1, Vector3d::Zero(), RandomRotation(rng)),
            Place(s2, offset, RandomRotation(rng)), &tally);
    }
    if (HasFatalFailure()) {
      ADD_FAILURE() << GeomTypeName(t1) << " vs " << GeomTypeName(t2);
      return;
    }
    std::printf(
        "%-9s vs %-9s: %d pairs (%d apart), worst lower - reference %.3g m, worst gap %.3g m\n",
        GeomTypeName(t1).c_str(), GeomTypeName(t2).c_str(), tally.pairs, tally.separated,
        tally.worst_excess, tally.worst_gap);
    EXPECT_GT(tally.separated, n / 10);
  }
  // Against a plane (a half-space), shapes above, across and below it.
  Tally tally;
  const GeomShape& plane = shapes.of(mjGEOM_PLANE)[0];
  for (int i = 0; i < n && !HasFatalFailure(); ++i) {
    const Vector3d offset(unit(rng), unit(rng), 0.3 * unit(rng) + 0.1);
    Check(Place(plane, Vector3d::Zero(), RandomRotation(rng)),
          Place(shapes.of(t1)[i % 3], RandomRotation(rng) * offset, RandomRotation(rng)), &tally);
  }
  std::printf(
      "plane     vs %-9s: %d pairs (%d apart), worst lower - reference %.3g m, worst gap %.3g m\n",
      GeomTypeName(t1).c_str(), tally.pairs, tally.separated, tally.worst_excess, tally.worst_gap);
}

// A height field of random elevations against every convex type, in random poses: never above
// the distance to the field's solid for either triangulation of its cells (each cell two
// triangular prisms down to the base), and wherever MuJoCo's own hfield routine finds contact at
// margin 0, at most its tolerance.
TEST(GeomDistanceHField, SoundForEitherTriangulationAndAgreesWithMujoco) {
  testing::TempDir dir;
  const std::string path = dir.Write("hfield.xml", R"(<mujoco>
    <asset><hfield name="h" nrow="5" ncol="6" size="0.5 0.4 0.2 0.1"/>
      <mesh name="m" vertex="0.1 0 0  -0.1 0.05 0  0 -0.08 0.05  0 0 -0.1  0.03 0.07 0.09"/></asset>
    <worldbody><geom name="field" type="hfield" hfield="h"/>
      <geom type="sphere" size="0.05"/><geom type="capsule" size="0.04 0.1"/>
      <geom type="ellipsoid" size="0.1 0.05 0.03"/><geom type="cylinder" size="0.05 0.08"/>
      <geom type="box" size="0.1 0.04 0.06"/><geom type="mesh" mesh="m"/></worldbody></mujoco>)");
  InstallMujocoHandlers();
  char error[512] = "";
  const ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  ASSERT_NE(model.get(), nullptr) << error;
  mjModel* m = model.get();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0), around(-0.6, 0.6), height(-0.1, 0.45);
  // Random elevations, written into the compiled model (MuJoCo reads them from there too).
  for (int i = 0; i < m->nhfielddata; ++i) m->hfield_data[i] = static_cast<float>(unit(rng));
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  const GeomShape field = ShapeOf(m, 0);
  ASSERT_EQ(field.core, CoreKind::kHField);
  std::array<mjContact, mjMAXCONPAIR> contacts;
  const double dx = 1.0 / (field.ncol - 1), dy = 0.8 / (field.nrow - 1);
  auto corner = [&](int r, int c, bool top) {
    const double z = top ? field.elevation[r * field.ncol + c] : -0.1;
    return Vector3d(-0.5 + c * dx, -0.4 + r * dy, z);
  };
  int touching = 0, pairs = 0;
  // 300 placements per geom type; 60 in sanitizer builds.
  const int placements = testing::CaseCount("URPLAN_HFIELD_PAIRS", 300, 60);
  for (int g = 1; g < m->ngeom; ++g) {
    const GeomShape shape = ShapeOf(m, g);
    for (int i = 0; i < placements; ++i) {
      const PlacedShape f = Place(field, Vector3d(0, 0, 0), RandomRotation(rng));
      const PlacedShape o =
          Place(shape, f.pos + f.rot * Vector3d(around(rng), around(rng), height(rng)),
                RandomRotation(rng));
      for (const auto& [id, s] : {std::pair{0, &f}, std::pair{g, &o}}) {
        Eigen::Map<Vector3d>(d->geom_xpos + 3 * id) = s->pos;
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * id) = s->rot;
      }
      const double lower = ShapeDistance(f, o, 1.0).lower;
      const double swapped = ShapeDistance(o, f, 1.0).lower;
      EXPECT_NEAR(lower, swapped, 1e-12);
      ++pairs;
      if (mjCOLLISIONFUNC[mjGEOM_HFIELD][m->geom_type[g]](m, d, contacts.data(), 0, g, 0.0) > 0) {
        ++touching;
        ASSERT_LE(lower, 1e-4) << GeomTypeName(m->geom_type[g]) << ": MuJoCo finds contact";
      }
      // The reference: every cell's two prisms, for both diagonals.
      for (int diagonal = 0; diagonal < 2; ++diagonal) {
        double reference = std::numeric_limits<double>::infinity();
        for (int r = 0; r + 1 < field.nrow; ++r) {
          for (int c = 0; c + 1 < field.ncol; ++c) {
            const int tri[2][2][3][2] = {{{{0, 0}, {0, 1}, {1, 1}}, {{0, 0}, {1, 1}, {1, 0}}},
                                         {{{0, 0}, {0, 1}, {1, 0}}, {{0, 1}, {1, 1}, {1, 0}}}};
            for (const auto& t : tri[diagonal]) {
              GeomShape prism;
              prism.core = CoreKind::kHull;
              for (const auto& v : t) {
                prism.vertices.push_back(corner(r + v[0], c + v[1], true));
                prism.vertices.push_back(corner(r + v[0], c + v[1], false));
              }
              const PlacedShape p = Place(prism, f.pos, f.rot);
              reference =
                  std::min(reference, ReferenceDistance(ReferenceShape(p), ReferenceShape(o)));
            }
          }
        }
        ASSERT_LE(lower, reference + 1e-9)
            << GeomTypeName(m->geom_type[g]) << " diagonal " << diagonal;
      }
    }
  }
  EXPECT_GT(touching, pairs / 20);
}

// The shapes are MuJoCo's: wherever MuJoCo's own narrow phase (margin 0) finds contact the bound
// is at most MuJoCo's tolerance, and wherever the bound says 1 mm apart MuJoCo finds none. Geoms
// are posed by writing geom_xpos / geom_xmat, which is all the narrow phase reads.
TEST_P(GeomDistance, AgreesWithMujocosContactTest) {
  const int t1 = GetParam();
  const Shapes shapes(200 + t1);
  const mjModel* m = shapes.model();
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  std::mt19937_64 rng(50 + t1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), reach(0.0, 0.6);
  std::array<mjContact, mjMAXCONPAIR> contacts;
  const int n = std::max(1000, PairsPerCombination() / 5);
  for (int t2 : kConvexTypes) {
    if (t2 < t1) continue;
    int touching = 0, apart = 0;
    for (int i = 0; i < n; ++i) {
      const int k1 = i % 3, k2 = (i / 3) % 3;
      const int g1 = shapes.geom(t1, k1), g2 = shapes.geom(t2, k2);
      if (g1 == g2) continue;
      const PlacedShape a = Place(shapes.of(t1)[k1], Vector3d::Zero(), RandomRotation(rng));
      const PlacedShape b = Place(
          shapes.of(t2)[k2], Vector3d(unit(rng), unit(rng), unit(rng)).normalized() * reach(rng),
          RandomRotation(rng));
      for (const auto& [g, s] : {std::pair{g1, &a}, std::pair{g2, &b}}) {
        Eigen::Map<Vector3d>(d->geom_xpos + 3 * g) = s->pos;
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g) = s->rot;
      }
      const int found = mjCOLLISIONFUNC[t1][t2](m, d, contacts.data(), g1, g2, 0.0);
      const double lower = ShapeDistance(a, b, 1.0).lower;
      if (found > 0) {
        ++touching;
        ASSERT_LE(lower, 1e-4) << GeomTypeName(t1) << " vs " << GeomTypeName(t2)
                               << ": MuJoCo finds contact, the bound says apart";
      } else if (lower > 1e-3) {
        ++apart;
      }
    }
    EXPECT_GT(touching, n / 50) << GeomTypeName(t1) << " vs " << GeomTypeName(t2);
    EXPECT_GT(apart, n / 10) << GeomTypeName(t1) << " vs " << GeomTypeName(t2);
  }
}

INSTANTIATE_TEST_SUITE_P(Types, GeomDistance, ::testing::ValuesIn(kConvexTypes),
                         [](const auto& info) { return GeomTypeName(info.param); });

// The case MuJoCo 2.2.2's capsule-capsule routine gets wrong at a margin: exactly parallel axes,
// the shorter capsule second (docs/PITFALLS.md). Exact distances, overlapping or apart.
TEST(GeomDistanceCases, ParallelCapsulesAreExact) {
  GeomShape post, link;
  post.core = link.core = CoreKind::kSegment;
  post.radius = 0.05;
  post.half = Vector3d(0, 0, 0.5);
  link.radius = 0.04;
  link.half = Vector3d(0, 0, 0.05);
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  for (double gap : {-0.098, -0.03, 0.0, 0.001, 0.05, 0.19}) {
    for (double z : {-0.6, -0.2, 0.0, 0.3, 0.5}) {
      const Vector3d at(0.09 + gap, 0, z);
      const double lower =
          ShapeDistance(Place(post, Vector3d::Zero(), identity), Place(link, at, identity), 1.0)
              .lower;
      // Nearest points: the link's axis beside the post's, or its end beyond the post's end.
      const double beyond = std::max(0.0, std::abs(z) - 0.55);
      const double exact = std::hypot(0.09 + gap, beyond) - 0.09;
      EXPECT_NEAR(lower, exact, 1e-8) << "gap " << gap << " z " << z;
    }
  }
}

// A capsule lying parallel to a box face (MuJoCo's capsule-box has its own face cases).
TEST(GeomDistanceCases, CapsuleParallelToBoxFace) {
  GeomShape box, capsule;
  box.core = CoreKind::kBox;
  box.half = Vector3d(0.3, 0.2, 0.1);
  capsule.core = CoreKind::kSegment;
  capsule.radius = 0.02;
  capsule.half = Vector3d(0, 0, 0.1);
  Eigen::Matrix3d lying;  // the capsule's axis along world x
  lying << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  for (double h : {0.001, 0.01, 0.1}) {
    const double lower = ShapeDistance(Place(box, Vector3d::Zero(), Eigen::Matrix3d::Identity()),
                                       Place(capsule, Vector3d(0.05, 0.0, 0.12 + h), lying), 1.0)
                             .lower;
    EXPECT_NEAR(lower, h, kDistanceTolerance + kDistanceRelTolerance * h);
    EXPECT_LE(lower, h);
  }
}

// The cap only stops refinement: a bound beyond it is still a bound, and below it is refined.
TEST(GeomDistanceCases, CapStopsRefinementOnly) {
  GeomShape box;
  box.core = CoreKind::kBox;
  box.half = Vector3d(0.1, 0.1, 0.1);
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const double far =
      ShapeDistance(Place(box, Vector3d::Zero(), r), Place(box, Vector3d(1.2, 0.3, 0), r), 0.1)
          .lower;
  EXPECT_GE(far, 0.1);
  EXPECT_LE(far, std::hypot(1.0, 0.1) + 1e-12);
  const double near =
      ShapeDistance(Place(box, Vector3d::Zero(), r), Place(box, Vector3d(0.25, 0.05, 0), r), 0.1)
          .lower;
  EXPECT_NEAR(near, 0.05, 1e-6);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// A mesh's shape holds its hull's vertices (MuJoCo's convex graph): in every direction their
// support is that of all the mesh's vertices, so every bound on the shape holds for the mesh.
TEST(MeshShape, HullVerticesHaveTheSupportOfAllTheMeshsVertices) {
  int meshes = 0, fewer = 0, climbed = 0;
  // A cube's corners with points inside it and on a face: only the corners are the hull's.
  testing::TempDir dir;
  const std::string inner = dir.Write(
      "inner.xml",
      "<mujoco><asset><mesh name=\"m\" vertex=\"0 0 0  1 0 0  0 1 0  1 1 0  0 0 1  1 0 1  0 1 1  "
      "1 1 1  0.5 0.5 0.5  0.2 0.3 0.4  0.5 0.5 1\"/></asset><worldbody><geom type=\"mesh\" "
      "mesh=\"m\"/></worldbody></mujoco>");
  for (const std::string& file : {testing::SourcePath("tests/data/mesh_arm/mesh_cell.xml"),
                                  testing::SourcePath("tests/data/mesh_arm/mesh_arm.xml"), inner}) {
    char error[1000] = "";
    const ModelPtr m(mj_loadXML(file.c_str(), nullptr, error, sizeof error));
    ASSERT_TRUE(m) << error;
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_type[g] != mjGEOM_MESH) continue;
      const GeomShape s = ShapeOf(m.get(), g);
      const int mesh = m->geom_dataid[g];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      ++meshes;
      fewer += static_cast<int>(s.vertices.size()) < m->mesh_vertnum[mesh];
      for (int k = 0; k < 200; ++k) {
        const Vector3d d(n(rng), n(rng), n(rng));
        double all = -INFINITY, hull = -INFINITY;
        for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) {
          all = std::max(all, d.dot(Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2])));
        }
        for (const Vector3d& p : s.vertices) hull = std::max(hull, d.dot(p));
        EXPECT_EQ(hull, all) << file << " geom " << g;
        if (!s.neighbours.empty()) {
          // Climbing the hull's edges reaches the same support.
          ++climbed;
          EXPECT_NEAR(s.vertices[HullSupportVertex(s, d)].dot(d), all, 1e-12)
              << file << " geom " << g;
        }
      }
    }
  }
  EXPECT_GE(meshes, 4);
  EXPECT_GE(fewer, 1);  // the cube's inner points are left out
  EXPECT_GE(climbed, 4 * 200);
}

// The capsule that covers a shape (CoverOf) holds its every vertex, and, for the curved ones,
// points sampled on their surfaces; around vertices it is no wider than their bounding sphere.
TEST(CoverCapsule, ContainsTheShape) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  auto distance_to_segment = [](const CoverCapsule& c, const Vector3d& p) {
    const Vector3d a = c.centre - c.half, e = 2.0 * c.half;
    const double ee = e.squaredNorm();
    const double t = ee > 0 ? std::clamp((p - a).dot(e) / ee, 0.0, 1.0) : 0.0;
    return (p - (a + t * e)).norm();
  };
  for (int trial = 0; trial < 200; ++trial) {
    GeomShape s;
    std::vector<Vector3d> surface;
    const Vector3d half(0.01 + std::abs(u(rng)), 0.01 + std::abs(u(rng)), 0.01 + std::abs(u(rng)));
    switch (trial % 4) {
      case 0: {  // a point cloud, elongated along a random direction
        s.core = CoreKind::kHull;
        const Vector3d axis = Vector3d(n(rng), n(rng), n(rng)).normalized();
        for (int k = 0; k < 40; ++k) {
          s.vertices.push_back(3.0 * u(rng) * axis + 0.3 * Vector3d(u(rng), u(rng), u(rng)));
        }
        surface = s.vertices;
        break;
      }
      case 1:
        s.core = CoreKind::kBox;
        s.half = half;
        for (int k = 0; k < 8; ++k) {
          surface.emplace_back(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(),
                               k & 4 ? half.z() : -half.z());
        }
        break;
      case 2: {
        s.core = CoreKind::kCylinder;
        s.half = Vector3d(half.x(), half.x(), half.z());
        for (int k = 0; k < 200; ++k) {
          const double a = 3.14159 * u(rng);
          surface.emplace_back(half.x() * std::cos(a), half.x() * std::sin(a),
                               k % 2 ? half.z() : -half.z());
        }
        break;
      }
      default: {
        s.core = CoreKind::kEllipsoid;
        s.half = half;
        for (int k = 0; k < 200; ++k) {
          surface.push_back(half.cwiseProduct(Vector3d(n(rng), n(rng), n(rng)).normalized()));
        }
        break;
      }
    }
    s.radius = trial % 3 == 0 ? 0.05 : 0.0;
    const CoverCapsule c = CoverOf(s);
    ASSERT_TRUE(c.ok) << trial;
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& p : surface) mean += p / static_cast<double>(surface.size());
    double farthest = 0.0;
    for (const Vector3d& p : surface) {
      EXPECT_LE(distance_to_segment(c, p) + s.radius, c.radius) << trial;
      farthest = std::max(farthest, (p - mean).norm());
    }
    // Of vertices (a hull's, a box's corners): no wider than their bounding sphere about the mean.
    if (trial % 4 <= 1) {
      EXPECT_LE(c.radius, farthest + s.radius + 1e-6) << trial;
    }
  }
  GeomShape plane;
  plane.core = CoreKind::kPlane;
  EXPECT_FALSE(CoverOf(plane).ok);
}

}  // namespace
}  // namespace urplan
