// Which geom pairs MuJoCo 2.2.2's mj_collision can test, read from the compiled model alone:
// the rules of its broad phase and mj_contactFilter (engine_collision_driver.c), applied pair by
// pair. Everything that decides whether urplan checks a pair starts here, so that "verified"
// means what MuJoCo would say, whatever the model: a base welded to the world collides with the
// first link, <flag filterparent="disable"/> makes parents and children collide, an explicit
// <pair> is collided whatever the filters say (and the two bodies' other geoms as usual).
#pragma once

#include <mujoco/mujoco.h>

#include <set>
#include <string>
#include <utility>

namespace urplan {

class CollisionRules {
 public:
  // Why MuJoCo does or does not test a pair of geoms.
  enum class Verdict {
    kExplicit,  // an explicit <pair>: always tested, whatever the filters
    kCollides,  // a dynamic pair that passes every filter
    kSameWeld,  // both geoms on one rigid group (the same weld body; world-static with world)
    kParent,    // the parent filter: neither welded to the world, one group the other's parent
    kExcluded,  // a <contact><exclude> of the two bodies
    kMasks,     // contype/conaffinity incompatible
  };

  explicit CollisionRules(const mjModel* m);

  Verdict Judge(int g1, int g2) const;
  // The same rules for a pair whose geoms are judged on other bodies than the model's (a placed
  // geom, src/model/scene.h): `body1`, `body2` the bodies whose <exclude>s count (the geoms'
  // own bodies in the model), `weld1`, `weld2` their rigid groups where they are now. No parent
  // filter.
  Verdict JudgePlaced(int g1, int g2, int body1, int body2, int weld1, int weld2) const;
  static bool Collides(Verdict v) { return v == Verdict::kExplicit || v == Verdict::kCollides; }
  static const char* Describe(Verdict v);

  // Non-empty when mj_collision never runs for this model (contacts or constraints disabled):
  // which <option><flag> does it.
  static std::string ContactsDisabled(const mjModel* m);

 private:
  const mjModel* m_;
  bool filterparent_ = true;
  std::set<std::pair<int, int>> explicit_geoms_;   // (min, max) geom ids
  std::set<std::pair<int, int>> excluded_bodies_;  // (min, max) body ids
};

}  // namespace urplan
