#include "src/model/collision_rules.h"

#include <algorithm>

namespace urplan {
namespace {

std::pair<int, int> Ordered(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

}  // namespace

CollisionRules::CollisionRules(const mjModel* m) : m_(m) {
  filterparent_ = !(m->opt.disableflags & mjDSBL_FILTERPARENT);
  for (int i = 0; i < m->npair; ++i) {
    const int g1 = m->pair_geom1[i], g2 = m->pair_geom2[i];
    explicit_geoms_.insert(Ordered(g1, g2));
  }
  for (int i = 0; i < m->nexclude; ++i) {
    // MuJoCo 2.2 stores ((body1 + 1) << 16) + body2 + 1 (other versions differ).
    static_assert(mjVERSION_HEADER >= 220 && mjVERSION_HEADER < 230,
                  "exclude_signature is decoded as MuJoCo 2.2 writes it");
    const int sig = m->exclude_signature[i];
    excluded_bodies_.insert(Ordered((sig >> 16) - 1, (sig & 0xFFFF) - 1));
  }
}

CollisionRules::Verdict CollisionRules::Judge(int g1, int g2) const {
  const mjModel* m = m_;
  if (explicit_geoms_.count(Ordered(g1, g2))) return Verdict::kExplicit;
  const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
  const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
  // Bodies welded together (both static, for one) are never a body pair of the broad phase.
  if (w1 == w2) return Verdict::kSameWeld;
  // The parent filter skips a pair of rigid groups when one carries the other, unless either is
  // welded to the world: a base fixed in the world collides with the links it carries.
  if (filterparent_ && w1 != 0 && w2 != 0 &&
      (w1 == m->body_weldid[m->body_parentid[w2]] || w2 == m->body_weldid[m->body_parentid[w1]])) {
    return Verdict::kParent;
  }
  // An explicit <pair> adds to its bodies' dynamic pairs: MuJoCo 2.2.2 still collides the
  // other geoms of the two bodies (measured: tests/soundness_harness_test.cc found the contrary
  // assumption false).
  if (excluded_bodies_.count(Ordered(b1, b2))) return Verdict::kExcluded;
  const bool compatible = (m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
                          (m->geom_contype[g2] & m->geom_conaffinity[g1]);
  if (!compatible) return Verdict::kMasks;
  return Verdict::kCollides;
}

CollisionRules::Verdict CollisionRules::JudgePlaced(int g1, int g2, int body1, int body2, int weld1,
                                                    int weld2) const {
  const mjModel* m = m_;
  if (explicit_geoms_.count(Ordered(g1, g2))) return Verdict::kExplicit;
  if (weld1 == weld2) return Verdict::kSameWeld;
  if (excluded_bodies_.count(Ordered(body1, body2))) return Verdict::kExcluded;
  const bool compatible = (m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
                          (m->geom_contype[g2] & m->geom_conaffinity[g1]);
  return compatible ? Verdict::kCollides : Verdict::kMasks;
}

const char* CollisionRules::Describe(Verdict v) {
  switch (v) {
    case Verdict::kExplicit:
      return "an explicit <pair>";
    case Verdict::kCollides:
      return "collided";
    case Verdict::kSameWeld:
      return "one rigid body (same weld)";
    case Verdict::kParent:
      return "parent and child (MuJoCo's parent filter)";
    case Verdict::kExcluded:
      return "a <contact><exclude> of the bodies";
    case Verdict::kMasks:
      return "contype/conaffinity do not match";
  }
  return "?";
}

std::string CollisionRules::ContactsDisabled(const mjModel* m) {
  if (m->opt.disableflags & mjDSBL_CONSTRAINT) return "<option><flag constraint=\"disable\"/>";
  if (m->opt.disableflags & mjDSBL_CONTACT) return "<option><flag contact=\"disable\"/>";
  return "";
}

}  // namespace urplan
