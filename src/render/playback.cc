#include "src/render/playback.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "src/collision/collision_checker.h"
#include "src/kinematics/kinematics.h"
#include "src/model/mujoco_ptr.h"

namespace urplan {

void Timeline::Add(const JointVector& from, const JointVector& to, const MoveProfile& profile,
                   double length) {
  if (length <= 0) return;
  pieces_.push_back({from, to, profile, duration_, length});
  duration_ += length;
}

Timeline Timeline::OfPath(const Path& path, const MoveParameters& move) {
  const std::size_t moves = path.empty() ? 0 : path.size() - 1;
  return Build(path, std::vector<MoveParameters>(moves, move),
               std::vector<double>(path.size(), 0.0));
}

Timeline Timeline::OfProgram(const ProgramMotion& motion) {
  return Build(motion.path, motion.moves, motion.hold);
}

Timeline Timeline::Build(const Path& path, const std::vector<MoveParameters>& moves,
                         const std::vector<double>& holds) {
  Timeline t;
  t.waypoints_ = path;
  const Timing timing = TimePath(path, moves);
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const MoveProfile& m = timing.moves[i - 1];
      t.Add(path[i - 1], path[i], m, m.duration);
    }
    t.Add(path[i], path[i], MoveProfile{}, holds[i]);
  }
  return t;
}

JointVector Timeline::At(double time) const {
  if (pieces_.empty()) return waypoints_.empty() ? JointVector::Zero() : waypoints_.front();
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), time,
                             [](double t, const Piece& p) { return t < p.start; });
  const Piece& p = it == pieces_.begin() ? pieces_.front() : *(it - 1);
  const double tau = std::clamp(time - p.start, 0.0, p.length);
  const double s = p.profile.duration > 0 ? MoveFraction(p.profile, tau) : 1.0;
  return p.from + s * (p.to - p.from);
}

int FrameCount(double duration, double fps) {
  return static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
}

std::vector<Eigen::Vector3d> TcpTrace(const std::shared_ptr<const Scene>& scene,
                                      const Timeline& timeline, int n) {
  std::vector<Eigen::Vector3d> out;
  if (!scene->has_tcp() || n < 2) return out;
  Kinematics kinematics(scene);
  for (int i = 0; i < n; ++i) {
    out.push_back(kinematics.TcpPose(timeline.At(timeline.duration() * i / (n - 1))).pos);
  }
  return out;
}

void AddOverviewGhosts(const Path& goal_side, Overlay* overlay) {
  const Timeline one_way = Timeline::OfPath(goal_side, MoveParameters{});
  for (const double f : {0.25, 0.5, 0.75}) {
    overlay->ghosts.push_back({one_way.At(f * one_way.duration()), 0.25f});
  }
  overlay->ghosts.push_back({goal_side.back(), 0.6f});
  overlay->tcp_marks.push_back({goal_side.front(), {0.1f, 0.75f, 0.2f, 1.0f}, "start"});
  overlay->tcp_marks.push_back({goal_side.back(), {0.85f, 0.1f, 0.1f, 1.0f}, "goal"});
}

namespace {

// The actuator of each arm joint, which must be a position servo (gain kp, bias -kp q).
std::array<int, kArmJoints> PositionActuators(const Scene& scene) {
  const mjModel* m = scene.model();
  std::array<int, kArmJoints> out;
  for (int i = 0; i < kArmJoints; ++i) {
    out[i] = -1;
    for (int a = 0; a < m->nu; ++a) {
      const bool on_joint =
          m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == scene.joint_ids()[i];
      const mjtNum* gain = m->actuator_gainprm + a * mjNGAIN;
      const mjtNum* bias = m->actuator_biasprm + a * mjNBIAS;
      const bool position = m->actuator_gaintype[a] == mjGAIN_FIXED &&
                            m->actuator_biastype[a] == mjBIAS_AFFINE && gain[0] > 0 &&
                            std::abs(bias[1] + gain[0]) <= 1e-9 * gain[0] && bias[0] == 0;
      if (on_joint && position) out[i] = a;
    }
    if (out[i] < 0) {
      throw InputError(scene.path() +
                       ": dynamic playback needs a position actuator (gain kp, "
                       "bias -kp q) on joint '" +
                       scene.joint_names()[i] + "'");
    }
  }
  return out;
}

class ContactLog {
 public:
  explicit ContactLog(const Scene& scene) : scene_(scene) {}
  void Add(int g1, int g2, double time, double depth) {
    if (g1 > g2) std::swap(g1, g2);
    auto [it, fresh] = seen_.try_emplace({g1, g2}, PlaybackContact{});
    if (fresh) {
      it->second = {scene_.GeomName(g1), scene_.GeomName(g2), time, depth};
      order_.push_back({g1, g2});
    }
    it->second.depth = std::max(it->second.depth, depth);
  }
  std::vector<PlaybackContact> Contacts() const {
    std::vector<PlaybackContact> out;
    for (const auto& key : order_) out.push_back(seen_.at(key));
    return out;
  }

 private:
  const Scene& scene_;
  std::map<std::pair<int, int>, PlaybackContact> seen_;
  std::vector<std::pair<int, int>> order_;
};

// Model-based tracking, as a UR controller does it: the servo gets a velocity reference through
// its set point (ctrl = q + kv/kp qdot, so its force is kp (q_ref - q) + kv (qdot_ref - qdot)),
// and qfrc_applied carries the torques the reference motion needs (inverse dynamics of its
// q, qdot, qddot: gravity, inertia, Coriolis), so that the servos only correct the error.
void Feedforward(const Scene& scene, const Timeline& timeline,
                 const std::array<int, kArmJoints>& actuators, mjData* d, mjData* inverse) {
  const mjModel* m = scene.model();
  constexpr double h = 1e-4;  // s, for the reference's derivatives by central differences
  const double t = d->time;
  const JointVector q = timeline.At(t), before = timeline.At(t - h), after = timeline.At(t + h);
  const JointVector qdot = (after - before) / (2 * h);
  const JointVector qddot = (after - 2 * q + before) / (h * h);
  mju_copy(inverse->qpos, d->qpos, m->nq);
  mju_zero(inverse->qvel, m->nv);
  mju_zero(inverse->qacc, m->nv);
  scene.SetArmQpos(q, inverse->qpos);
  for (int i = 0; i < kArmJoints; ++i) {
    const int dof = m->jnt_dofadr[scene.joint_ids()[i]];
    inverse->qvel[dof] = qdot[i];
    inverse->qacc[dof] = qddot[i];
  }
  mj_inverse(m, inverse);
  mju_zero(d->qfrc_applied, m->nv);
  for (int i = 0; i < kArmJoints; ++i) {
    const int a = actuators[i];
    const int dof = m->jnt_dofadr[scene.joint_ids()[i]];
    const mjtNum kp = m->actuator_gainprm[a * mjNGAIN];
    const mjtNum kv = -m->actuator_biasprm[a * mjNBIAS + 2];
    d->ctrl[a] = q[i] + kv / kp * qdot[i];
    d->qfrc_applied[dof] = inverse->qfrc_inverse[dof];
  }
}

}  // namespace

PlaybackReport Play(const std::shared_ptr<const Scene>& scene, const Timeline& timeline,
                    Renderer* renderer, FrameSink* sink, const Overlay& overlay,
                    const PlaybackOptions& options) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) throw InputError("fps must be > 0");
  const auto t0 = std::chrono::steady_clock::now();
  PlaybackReport report;
  report.duration = timeline.duration();
  const int frames = FrameCount(timeline.duration(), options.fps);
  ContactLog log(*scene);
  Overlay frame_overlay = overlay;
  auto emit = [&](auto&& render) {
    if (renderer && sink) sink->Write(render());
    ++report.frames;
    if (options.progress) options.progress(report.frames, frames);
  };

  if (!options.dynamic) {
    CollisionChecker checker(scene);
    for (int k = 0; k < frames; ++k) {
      const double t = k / options.fps;
      const JointVector q = timeline.At(t);
      frame_overlay.red_geoms = overlay.red_geoms;
      for (const Contact& c : checker.Contacts(q)) {
        log.Add(c.geom1, c.geom2, t, -c.dist);
        if (options.show_contacts) {
          for (const int g : {c.geom1, c.geom2}) {
            if (scene->geom_role(g) != GeomRole::kEnvironment) frame_overlay.red_geoms.push_back(g);
          }
        }
      }
      emit([&]() -> const Image& { return renderer->Render(q, frame_overlay); });
    }
  } else {
    const std::array<int, kArmJoints> actuators = PositionActuators(*scene);
    const mjModel* m = scene->model();
    const DataPtr data = MakeData(m);
    const DataPtr inverse_data = MakeData(m);
    mjData* d = data.get();
    mjData* inverse = inverse_data.get();
    scene->SetArmQpos(timeline.At(0.0), d->qpos);
    for (int i = 0; i < kArmJoints; ++i) d->ctrl[actuators[i]] = timeline.At(0.0)[i];
    mj_forward(m, d);
    const auto& addresses = scene->qpos_addresses();
    int next_frame = 0;
    const double end = timeline.duration() + options.settle_s;
    while (true) {
      // Frames at their times, rendered from the state reached.
      while (next_frame < frames && d->time >= next_frame / options.fps - 1e-12) {
        frame_overlay.red_geoms = overlay.red_geoms;
        for (int c = 0; c < d->ncon && options.show_contacts; ++c) {
          const mjContact& con = d->contact[c];
          for (const int g : {con.geom1, con.geom2}) {
            if (con.dist < 0 && scene->geom_role(g) == GeomRole::kArm) {
              frame_overlay.red_geoms.push_back(g);
            }
          }
        }
        emit([&]() -> const Image& { return renderer->Render(d, frame_overlay); });
        ++next_frame;
      }
      if (d->time >= end) break;
      if (options.feedforward) {
        Feedforward(*scene, timeline, actuators, d, inverse);
      } else {
        const JointVector reference = timeline.At(d->time);
        for (int i = 0; i < kArmJoints; ++i) d->ctrl[actuators[i]] = reference[i];
      }
      mj_step(m, d);
      for (int i = 0; i < kArmJoints; ++i) {
        const int dof = m->jnt_dofadr[scene->joint_ids()[i]];
        report.peak_torque[i] =
            std::max(report.peak_torque[i],
                     std::abs(d->actuator_force[actuators[i]] + d->qfrc_applied[dof]));
      }
      const JointVector target = timeline.At(d->time);
      for (int i = 0; i < kArmJoints; ++i) {
        report.max_tracking_error[i] =
            std::max(report.max_tracking_error[i], std::abs(d->qpos[addresses[i]] - target[i]));
      }
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        const bool arm = scene->geom_role(con.geom1) == GeomRole::kArm ||
                         scene->geom_role(con.geom2) == GeomRole::kArm;
        if (arm && con.dist < 0) log.Add(con.geom1, con.geom2, d->time, -con.dist);
      }
    }
  }
  if (sink) sink->Finish();
  report.contacts = log.Contacts();
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace urplan
