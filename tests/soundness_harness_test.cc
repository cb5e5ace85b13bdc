// A differential soundness harness: random six-hinge arms (random link lengths, joint offsets and
// axes, references, several hinges on one body, random geom types on the links, base and tool
// (meshes among them: random point clouds, collided as their hulls),
// random obstacles, random filters: contype/conaffinity, <exclude>, explicit <pair>,
// filterparent) and grazing segments (a point bisected to 0-2 mm of contact, then a segment
// through it, one joint or several, at times on whole degrees). Every certificate urplan gives
// (verify's Certifier, plan's EdgeCertifier, blended corners, the start box) is judged by MuJoCo
// itself: mj_kinematics + mj_collision at margin 0, densely (<= 0.02° per sample on a segment).
// CI runs a slice; URPLAN_SOUNDNESS_MODELS and URPLAN_SOUNDNESS_POINTS run more (the closing
// note's long run), URPLAN_SOUNDNESS_SEED another set of models.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>

#include "src/certify/blend.h"
#include "src/certify/certifier.h"
#include "src/certify/edge_certifier.h"
#include "src/collision/collision_checker.h"
#include "src/kinematics/kinematics.h"
#include "src/model/mujoco_ptr.h"
#include "tests/harness_random.h"
#include "tests/mujoco_judge.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::Chance;
using testing::Pick;
using testing::Rng;
using testing::Uniform;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string Vec(double a, double b, double c) { return Num(a) + " " + Num(b) + " " + Num(c); }

// A random geom of a random type about `centre` (for links: along the segment centre-tip).
// A mesh is a random cloud of 6 to 20 points (MuJoCo collides its hull; points inside it are
// left out of the shape), its asset added to `assets`.
std::string RandomGeom(Rng& rng, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                       const std::string& name, const std::string& filter, std::string& assets) {
  const int type = Pick(rng, 6);
  const double r = Uniform(rng, 0.01, 0.04);
  const Eigen::Vector3d mid = (from + to) / 2;
  std::string g = "<geom name=\"" + name + "\" " + filter;
  const std::string euler =
      " euler=\"" + Vec(Uniform(rng, -3, 3), Uniform(rng, -3, 3), Uniform(rng, -3, 3)) + "\"";
  switch (type) {
    case 0:
      g += " type=\"capsule\" size=\"" + Num(r) + "\" fromto=\"" + Vec(from[0], from[1], from[2]) +
           " " + Vec(to[0], to[1], to[2]) + "\"";
      break;
    case 1:
      g += " type=\"sphere\" size=\"" + Num(r) + "\" pos=\"" + Vec(to[0], to[1], to[2]) + "\"";
      break;
    case 2:
      g += " type=\"box\" size=\"" +
           Vec(Uniform(rng, 0.005, 0.05), Uniform(rng, 0.005, 0.05), Uniform(rng, 0.005, 0.05)) +
           "\" pos=\"" + Vec(mid[0], mid[1], mid[2]) + "\"" + euler;
      break;
    case 3:
      g += " type=\"cylinder\" size=\"" + Num(r) + "\" fromto=\"" + Vec(from[0], from[1], from[2]) +
           " " + Vec(to[0], to[1], to[2]) + "\"";
      break;
    case 5: {
      std::string vertex;
      const int n = 6 + Pick(rng, 15);
      for (int i = 0; i < n; ++i) {
        vertex += (i ? "  " : "") + Vec(Uniform(rng, -0.04, 0.04), Uniform(rng, -0.04, 0.04),
                                        Uniform(rng, -0.04, 0.04));
      }
      assets += "    <mesh name=\"" + name + "_mesh\" vertex=\"" + vertex + "\"/>\n";
      g += " type=\"mesh\" mesh=\"" + name + "_mesh\" pos=\"" + Vec(mid[0], mid[1], mid[2]) + "\"" +
           euler;
      break;
    }
    default:
      g += " type=\"ellipsoid\" size=\"" +
           Vec(Uniform(rng, 0.01, 0.05), Uniform(rng, 0.01, 0.05), Uniform(rng, 0.01, 0.05)) +
           "\" pos=\"" + Vec(mid[0], mid[1], mid[2]) + "\"" + euler;
  }
  // A segment of zero length cannot be a capsule or cylinder.
  if ((type == 0 || type == 3) && (to - from).norm() < 1e-3) {
    g = "<geom name=\"" + name + "\" " + filter + " type=\"sphere\" size=\"" + Num(r) +
        "\" pos=\"" + Vec(to[0], to[1], to[2]) + "\"";
  }
  return g + "/>";
}

std::string Filter(Rng& rng) {
  if (!Chance(rng, 0.25)) return "";
  return "contype=\"" + std::to_string(Pick(rng, 4)) + "\" conaffinity=\"" +
         std::to_string(Pick(rng, 4)) + "\"";
}

Eigen::Vector3d RandomAxis(Rng& rng) {
  if (Chance(rng, 0.7)) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    a[Pick(rng, 3)] = Chance(rng, 0.5) ? 1 : -1;
    return a;
  }
  Eigen::Vector3d a(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  return a.norm() < 0.1 ? Eigen::Vector3d::UnitZ() : a.normalized();
}

// A random arm among random obstacles.
std::string GenerateModel(Rng& rng) {
  std::ostringstream x;
  const bool no_filterparent = Chance(rng, 0.3);
  x << "<mujoco model=\"generated\">\n  <compiler angle=\"radian\"/>\n";
  if (no_filterparent) x << "  <option><flag filterparent=\"disable\"/></option>\n";
  x << "  <worldbody>\n";
  std::vector<std::string> obstacles, link_geoms, bodies;
  std::string assets;  // the meshes' (written after the world)
  const int nobs = 3 + Pick(rng, 6);
  for (int i = 0; i < nobs; ++i) {
    const double radius = Uniform(rng, 0.25, 0.8), angle = Uniform(rng, -kPi, kPi);
    const Eigen::Vector3d c(radius * std::cos(angle), radius * std::sin(angle),
                            Uniform(rng, 0.0, 0.8));
    const Eigen::Vector3d d(Uniform(rng, -0.2, 0.2), Uniform(rng, -0.2, 0.2),
                            Uniform(rng, -0.2, 0.2));
    const std::string name = "obs" + std::to_string(i);
    x << "    " << RandomGeom(rng, c - d, c + d, name, Filter(rng), assets) << "\n";
    obstacles.push_back(name);
  }
  x << "    <body name=\"base\">\n      "
    << RandomGeom(rng, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.04), "base_geom", "",
                  assets)
    << "\n";
  bodies.push_back("base");
  // Six hinges over bodies; a hinge shares the previous one's body at times.
  int open = 0;
  for (int j = 0; j < kArmJoints; ++j) {
    const bool same_body = j > 0 && Chance(rng, 0.25);
    if (!same_body) {
      const double length = Uniform(rng, 0.05, 0.35);
      const Eigen::Vector3d pos =
          j == 0 ? Eigen::Vector3d(0, 0, Uniform(rng, 0.05, 0.15))
                 : Eigen::Vector3d(Uniform(rng, -0.05, 0.05), Uniform(rng, -0.05, 0.05), length);
      const std::string name = "l" + std::to_string(j + 1);
      x << "      <body name=\"" << name << "\" pos=\"" << Vec(pos[0], pos[1], pos[2]) << "\"";
      if (Chance(rng, 0.5)) {
        x << " euler=\"" << Vec(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1))
          << "\"";
      }
      x << ">\n";
      ++open;
      bodies.push_back(name);
      const Eigen::Vector3d tip(Uniform(rng, -0.03, 0.03), Uniform(rng, -0.03, 0.03),
                                Uniform(rng, 0.05, 0.3));
      for (int k = 0; k < 1 + Pick(rng, 2); ++k) {
        const std::string g = name + "_g" + std::to_string(k);
        x << "        "
          << RandomGeom(rng, Eigen::Vector3d(0, 0, Uniform(rng, 0.03, 0.06)), tip, g, Filter(rng),
                        assets)
          << "\n";
        link_geoms.push_back(g);
      }
    }
    const Eigen::Vector3d axis = RandomAxis(rng);
    x << "        <joint name=\"j" << j + 1 << "\" axis=\"" << Vec(axis[0], axis[1], axis[2])
      << "\" pos=\""
      << Vec(Uniform(rng, -0.03, 0.03), Uniform(rng, -0.03, 0.03), Uniform(rng, -0.03, 0.03))
      << "\" limited=\"true\" range=\"" << Num(Uniform(rng, -3.1, -1)) << " "
      << Num(Uniform(rng, 1, 3.1)) << "\"";
    if (Chance(rng, 0.2)) x << " ref=\"" << Num(Uniform(rng, -0.5, 0.5)) << "\"";
    x << "/>\n";
  }
  // The tool: a box or another shape, and the TCP.
  const Eigen::Vector3d tool(0, 0, Uniform(rng, 0.05, 0.2));
  x << "        " << RandomGeom(rng, Eigen::Vector3d(0, 0, 0.02), tool, "tool", Filter(rng), assets)
    << "\n";
  x << "        <site name=\"tcp\" pos=\"" << Vec(tool[0], tool[1], tool[2]) << "\"/>\n";
  for (int i = 0; i < open; ++i) x << "      </body>\n";
  x << "    </body>\n  </worldbody>\n";
  // Filters: exclusions, and an explicit pair between an obstacle and a link geom.
  std::string contact;
  if (Chance(rng, 0.4)) {
    const int a = Pick(rng, static_cast<int>(bodies.size()));
    int b = Pick(rng, static_cast<int>(bodies.size()));
    if (a != b) {
      contact += "    <exclude body1=\"" + bodies[a] + "\" body2=\"" + bodies[b] + "\"/>\n";
    }
  }
  if (Chance(rng, 0.3)) {
    contact += "    <pair geom1=\"" + obstacles[Pick(rng, static_cast<int>(obstacles.size()))] +
               "\" geom2=\"" + link_geoms[Pick(rng, static_cast<int>(link_geoms.size()))] +
               "\"/>\n";
  }
  if (!contact.empty()) x << "  <contact>\n" << contact << "  </contact>\n";
  if (!assets.empty()) x << "  <asset>\n" << assets << "  </asset>\n";
  x << "</mujoco>\n";
  return x.str();
}

// MuJoCo's convex routines (MPR) report depths of ~1e-9 m for shapes that only touch; a contact
// deeper than this under a certificate is a false certificate.
constexpr double kTolerance = 1e-7;

struct Tally {
  int models = 0, refused_models = 0, excluded_by_refusal = 0;
  std::int64_t points = 0, segments = 0, certified = 0, edge_certified = 0, padded_certified = 0,
               blends = 0, blends_certified = 0, boxes = 0, boxes_certified = 0, samples = 0,
               speed_samples = 0;
  std::int64_t false_certificates = 0;
  std::vector<std::string> failures;
};

void RunModel(Rng& rng, int points, Tally* t) {
  testing::TempDir dir;
  const std::string path = dir.Write("arm.xml", GenerateModel(rng));
  SceneOptions options;
  std::shared_ptr<const Scene> scene;
  // A refused model (robot bodies in contact everywhere) loads once the named pair is excluded,
  // as a user would do it.
  for (int attempt = 0; attempt < 12 && !scene; ++attempt) {
    try {
      scene = Scene::Load(path, options);
    } catch (const InputError& e) {
      const std::string text = e.what();
      const auto at = text.find("--exclude ");
      if (at == std::string::npos) {
        ++t->refused_models;  // refused for another reason (a geom type, a joint): fine
        return;
      }
      const std::string pair = text.substr(at + 10, text.find(' ', at + 10) - at - 10);
      options.exclude.push_back(ParseBodyPair(pair, "exclude"));
      ++t->excluded_by_refusal;
    }
  }
  if (!scene) {
    ++t->refused_models;
    return;
  }
  ++t->models;
  CollisionChecker checker(scene);
  testing::MujocoJudge judge(*scene);
  Certifier certifier(checker, 0.0), padded(checker, 1e-3);
  EdgeCertifier edges(checker, 0.0), padded_edges(checker, 1e-3);
  Kinematics kinematics(scene);
  BlendCertifier blends(checker, kinematics, 0.0);
  auto random_q = [&] {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) q[i] = Uniform(rng, scene->lower()[i], scene->upper()[i]);
    return q;
  };
  auto fail = [&](const std::string& what) {
    ++t->false_certificates;
    if (t->failures.size() < 10) {
      t->failures.push_back(what + "; model:\n" + testing::ReadFile(path));
    }
  };
  auto report = [&](const std::string& what, double depth) {
    fail(what + ": MuJoCo finds a contact " + Num(-depth * 1e3) + " mm deep");
  };
  // The motion bound every certifier rests on: no point of an arm geom (points of its bounding
  // sphere, rigid with it) moves faster than geom_reach . |dq|, measured by finite differences
  // along random segments.
  for (int k = 0; k < 4; ++k) {
    const JointVector a = random_q(), b = random_q();
    const int steps = 64;
    std::vector<Eigen::Vector3d> before;
    for (int i = 0; i <= steps; ++i) {
      checker.Place(a + (b - a) * (double(i) / steps));
      const mjData* d = checker.data();
      std::vector<Eigen::Vector3d> now;
      Rng points_rng(k);  // the same points of each geom at every step
      for (int g = 0; g < scene->model()->ngeom; ++g) {
        if (scene->geom_role(g) != GeomRole::kArm) continue;
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->geom_xmat +
                                                                                 9 * g);
        const Eigen::Vector3d centre(d->geom_xpos + 3 * g);
        for (int p = 0; p < 4; ++p) {
          Eigen::Vector3d local(Uniform(points_rng, -1, 1), Uniform(points_rng, -1, 1),
                                Uniform(points_rng, -1, 1));
          local *= scene->model()->geom_rbound[g] / std::max(1.0, local.norm());
          now.push_back(centre + rot * local);
        }
      }
      if (i > 0) {
        std::size_t n = 0;
        for (int g = 0; g < scene->model()->ngeom; ++g) {
          if (scene->geom_role(g) != GeomRole::kArm) continue;
          const double bound = scene->geom_reach(g).dot((b - a).cwiseAbs()) / steps;
          for (int p = 0; p < 4; ++p, ++n) {
            ++t->speed_samples;
            // A chord is no longer than the arc it spans.
            if ((now[n] - before[n]).norm() > bound * (1 + 1e-9) + 1e-12) {
              fail("geom " + scene->GeomName(g) + " moves " + Num((now[n] - before[n]).norm()) +
                   " m in a step bounded by " + Num(bound) + " m");
            }
          }
        }
      }
      before = now;
    }
  }
  for (int point = 0; point < points; ++point) {
    // A grazing point: bisect between a free configuration and one in contact to within a random
    // 0-2 mm of contact (a checker padded by that much is the test).
    const double target = Uniform(rng, 0.0, 2e-3);
    CollisionChecker near(scene, CheckerOptions{target});
    JointVector free_q, hit_q;
    bool have_free = false, have_hit = false;
    for (int k = 0; k < 100 && !(have_free && have_hit); ++k) {
      const JointVector q = random_q();
      if (near.IsValid(q)) {
        if (!have_free) free_q = q, have_free = true;
      } else if (!have_hit) {
        hit_q = q, have_hit = true;
      }
    }
    if (!have_free || !have_hit) continue;
    for (int k = 0; k < 40; ++k) {
      const JointVector mid = (free_q + hit_q) / 2;
      (near.IsValid(mid) ? free_q : hit_q) = mid;
    }
    const JointVector centre = free_q;
    ++t->points;
    // A segment through it: one joint or several, at times from whole degrees.
    JointVector dir = JointVector::Zero();
    if (Chance(rng, 0.4)) {
      dir[Pick(rng, kArmJoints)] = 1;
    } else {
      for (int i = 0; i < kArmJoints; ++i) dir[i] = Uniform(rng, -1, 1);
      dir /= dir.cwiseAbs().maxCoeff();
    }
    const double half = Uniform(rng, 0.01, 0.25);
    JointVector a = centre - half * dir, b = centre + half * dir;
    if (Chance(rng, 0.3)) {
      for (int i = 0; i < kArmJoints; ++i) {
        a[i] = std::round(a[i] * 180 / kPi) * kPi / 180;
        b[i] = std::round(b[i] * 180 / kPi) * kPi / 180;
      }
    }
    if (scene->WithinLimits(a) && scene->WithinLimits(b)) {
      ++t->segments;
      const bool c0 = certifier.Certify(a, b).certified;
      const bool c1 = padded.Certify(a, b).certified;
      const bool e0 = edges.Certify(a, b).certified;
      const bool e1 = padded_edges.Certify(a, b).certified;
      t->certified += c0;
      t->padded_certified += c1 + e1;
      t->edge_certified += e0;
      if (c0 || c1 || e0 || e1) {
        const double depth = judge.SegmentDepth(a, b);
        if (depth < -kTolerance) {
          std::ostringstream s;
          s << "segment certified (verify " << c0 << ", padded " << c1 << ", edge " << e0
            << ", padded edge " << e1 << ") from [" << a.transpose() << "] to [" << b.transpose()
            << "]";
          report(s.str(), depth);
        }
      }
    }
    // A blended corner at the grazing point.
    {
      JointVector d2;
      for (int i = 0; i < kArmJoints; ++i) d2[i] = Uniform(rng, -1, 1);
      const JointVector previous = centre - Uniform(rng, 0.05, 0.4) * dir;
      const JointVector next = centre + Uniform(rng, 0.05, 0.4) * d2 / d2.cwiseAbs().maxCoeff();
      if (scene->WithinLimits(previous) && scene->WithinLimits(next) &&
          certifier.Certify(previous, centre).certified &&
          certifier.Certify(centre, next).certified) {
        ++t->blends;
        const double r = Uniform(rng, 0.005, 0.1);
        const BlendCertificate c = blends.Certify(previous, centre, next, r);
        if (c.certified) {
          ++t->blends_certified;
          const JointVector enter = centre + c.enter * (previous - centre);
          const JointVector exit = centre + c.exit * (next - centre);
          double depth = std::min(
              judge.SegmentDepth(enter, exit),
              std::min(judge.SegmentDepth(centre, enter), judge.SegmentDepth(centre, exit)));
          for (int k = 0; k < 300; ++k) {
            double u = Uniform(rng, 0, 1), v = Uniform(rng, 0, 1);
            if (u + v > 1) u = 1 - u, v = 1 - v;
            depth =
                std::min(depth, judge.Depth(centre + u * (enter - centre) + v * (exit - centre)));
          }
          if (depth < -kTolerance)
            report("blend certified at a grazing corner, r = " + Num(r), depth);
          // Beyond the extents, over the whole segments, the TCP is outside the sphere.
          const Eigen::Vector3d tcp = kinematics.TcpPose(centre).pos;
          for (int k = 1; k <= 200; ++k) {
            for (const auto& [from, to] : {std::pair{enter, previous}, {exit, next}}) {
              const JointVector q = from + (to - from) * (k / 200.0);
              if (!((kinematics.TcpPose(q).pos - tcp).norm() > r * (1 - 1e-9))) {
                fail("blend extent: the TCP is within r of the corner's beyond it");
              }
            }
          }
        }
      }
    }
    // A start box about the grazing point.
    {
      ++t->boxes;
      const double h = Uniform(rng, 0.0005, 0.02);
      const BoxCertificate box = CertifyBox(checker, centre, h, 0.0, 512);
      if (box.certified) {
        ++t->boxes_certified;
        double depth = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 16; ++k) {
          JointVector corner = centre;
          for (int i = 0; i < kArmJoints; ++i) corner[i] += Chance(rng, 0.5) ? h : -h;
          depth = std::min(depth, judge.SegmentDepth(corner, centre));
        }
        for (int k = 0; k < 100; ++k) {
          JointVector q = centre;
          for (int i = 0; i < kArmJoints; ++i) q[i] += Uniform(rng, -h, h);
          depth = std::min(depth, judge.Depth(q));
        }
        if (depth < -kTolerance) report("start box of half width " + Num(h), depth);
      }
    }
  }
  t->samples += judge.samples();
}

TEST(SoundnessHarness, NoCertificateMuJoCoContradictsOnRandomModels) {
  const int models = testing::CaseCount("URPLAN_SOUNDNESS_MODELS", 6, 2);
  const int points = testing::CaseCount("URPLAN_SOUNDNESS_POINTS", 40, 15);
  const char* seed_env = std::getenv("URPLAN_SOUNDNESS_SEED");
  Rng rng(seed_env ? std::strtoull(seed_env, nullptr, 10) : 11);
  Tally t;
  for (int i = 0; i < models; ++i) RunModel(rng, points, &t);
  std::printf(
      "[ soundness] %d models (%d refused, %d exclusions after a refusal), %lld grazing points, "
      "%lld segments: verify certified %lld, edge %lld, padded %lld; blends %lld/%lld; boxes "
      "%lld/%lld; %lld MuJoCo samples; %lld speed samples; false certificates: %lld\n",
      t.models, t.refused_models, t.excluded_by_refusal, (long long)t.points, (long long)t.segments,
      (long long)t.certified, (long long)t.edge_certified, (long long)t.padded_certified,
      (long long)t.blends_certified, (long long)t.blends, (long long)t.boxes_certified,
      (long long)t.boxes, (long long)t.samples, (long long)t.speed_samples,
      (long long)t.false_certificates);
  for (const std::string& f : t.failures) ADD_FAILURE() << f;
  EXPECT_EQ(t.false_certificates, 0);
  // The slice shows the cases: models loaded, segments certified near contact.
  EXPECT_GE(t.models, models / 2);
  EXPECT_GT(t.certified, 0);
  EXPECT_GT(t.edge_certified, 0);
}

}  // namespace
}  // namespace urplan
