#include "src/render/renderer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <set>

namespace urplan {
namespace {

constexpr int kGeomBudget = 30000;  // overlay geoms the scene has room for
constexpr float kObstacle[4] = {0.95f, 0.55f, 0.15f, 1.0f};
constexpr float kContact[4] = {0.9f, 0.1f, 0.1f, 1.0f};
constexpr float kTrace[4] = {0.1f, 0.6f, 1.0f, 1.0f};
constexpr float kLine[4] = {0.2f, 0.8f, 0.3f, 0.8f};

bool IsDefaultGrey(const float* rgba) {
  return rgba[0] == 0.5f && rgba[1] == 0.5f && rgba[2] == 0.5f && rgba[3] == 1.0f;
}

}  // namespace

Renderer::Renderer(std::shared_ptr<const Scene> scene, const RenderOptions& options,
                   EglContext& context)
    : scene_(std::move(scene)), options_(options) {
  mjv_defaultScene(&scn_);
  mjr_defaultContext(&con_);
  try {
    Build(context);
  } catch (...) {
    Release();  // a constructor that throws runs no destructor
    throw;
  }
}

void Renderer::Build(EglContext& context) {
  if (options_.width <= 0 || options_.height <= 0 || options_.width > 8192 ||
      options_.height > 8192) {
    throw RenderError("image size " + std::to_string(options_.width) + "x" +
                      std::to_string(options_.height) + " is outside 1..8192 pixels");
  }
  context.MakeCurrent();
  model_ = CopyModel(scene_->model());
  mjVisual& vis = model_->vis;
  if (options_.width > vis.global.offwidth || options_.height > vis.global.offheight) {
    // The model's <visual><global offwidth offheight> is smaller: render with a larger copy.
    vis.global.offwidth = std::max(vis.global.offwidth, options_.width);
    vis.global.offheight = std::max(vis.global.offheight, options_.height);
    enlarged_ = true;
  }
  if (!options_.high_quality) vis.quality.offsamples = 0;
  data_ = MakeData(model_.get());
  ghost_ = MakeData(model_.get());
  mjv_defaultCamera(&cam_);
  mjv_defaultOption(&opt_);
  mjv_defaultPerturb(&pert_);
  mjv_makeScene(model_.get(), &scn_, model_->ngeom * 10 + kGeomBudget);
  mjr_makeContext(model_.get(), &con_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN || con_.offWidth < options_.width ||
      con_.offHeight < options_.height) {
    throw RenderError("the OpenGL driver could not make a " + std::to_string(options_.width) + "x" +
                      std::to_string(options_.height) + " offscreen buffer");
  }
  scn_.flags[mjRND_SHADOW] = options_.high_quality;
  scn_.flags[mjRND_REFLECTION] = options_.high_quality;

  const CameraSpec& c = options_.camera;
  if (!c.name.empty()) {
    const int id = mj_name2id(model_.get(), mjOBJ_CAMERA, c.name.c_str());
    if (id < 0) {
      std::vector<std::string> names;
      for (int i = 0; i < model_->ncam; ++i) {
        const char* name = mj_id2name(model_.get(), mjOBJ_CAMERA, i);
        names.push_back(name ? name : "camera" + std::to_string(i));
      }
      throw RenderError(
          "the scene has no camera '" + c.name + "'; its cameras: " +
          (names.empty() ? std::string("none (use the free camera options)") : JoinNames(names)));
    }
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = id;
  } else if (!c.free() && model_->ncam > 0) {
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = 0;
  } else {
    // The free camera frames the arm's workspace: the sphere its chain can reach about its base
    // (the model's extent, set by a large table or floor, would leave the arm a few pixels).
    cam_.type = mjCAMERA_FREE;
    cam_.azimuth = c.azimuth.value_or(135.0);
    cam_.elevation = c.elevation.value_or(-25.0);
    mj_kinematics(model_.get(), data_.get());
    const int base = model_->jnt_bodyid[scene_->joint_ids()[0]];
    double reach = 0.0;
    const int tip = scene_->has_tcp() ? scene_->tcp().body
                                      : model_->jnt_bodyid[scene_->joint_ids()[kArmJoints - 1]];
    for (int b = tip; b > base && b > 0; b = model_->body_parentid[b]) {
      reach += Eigen::Map<const Eigen::Vector3d>(model_->body_pos + 3 * b).norm();
    }
    if (scene_->has_tcp()) reach += scene_->tcp().pos.norm();
    const Eigen::Vector3d centre = Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * base) +
                                   Eigen::Vector3d(0, 0, 0.25 * reach);
    const double fovy = model_->vis.global.fovy * kPi / 180.0;
    const double framed = reach > 0 ? 0.8 * reach / std::sin(fovy / 2) : 2.2 * model_->stat.extent;
    cam_.distance = c.distance.value_or(framed);
    const Eigen::Vector3d lookat = c.lookat.value_or(centre);
    for (int i = 0; i < 3; ++i) cam_.lookat[i] = lookat[i];
  }
  image_.width = options_.width;
  image_.height = options_.height;
  image_.rgb.resize(static_cast<std::size_t>(options_.width) * options_.height * 3);
  flipped_.resize(image_.rgb.size());
}

Renderer::~Renderer() { Release(); }

void Renderer::LookAt(const Eigen::Vector3d& lookat, double distance) {
  if (cam_.type != mjCAMERA_FREE) {
    cam_.type = mjCAMERA_FREE;
    cam_.azimuth = options_.camera.azimuth.value_or(135.0);
    cam_.elevation = options_.camera.elevation.value_or(-25.0);
  }
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = lookat[i];
  cam_.distance = distance;
}

void Renderer::Release() {
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  ghost_.reset();
  data_.reset();
  model_.reset();
}

void Renderer::AddGeom(int type, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width,
                       const float rgba[4]) {
  if (scn_.ngeom >= scn_.maxgeom) return;
  mjvGeom* g = scn_.geoms + scn_.ngeom++;
  const mjtNum size[3] = {width, width, width};
  mjv_initGeom(g, type, size, nullptr, nullptr, rgba);
  mjv_makeConnector(g, type, width, a[0], a[1], a[2], b[0], b[1], b[2]);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
}

void Renderer::AddShape(int type, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot,
                        const Eigen::Vector3d& half, const float rgba[4]) {
  if (scn_.ngeom >= scn_.maxgeom) return;
  mjvGeom* g = scn_.geoms + scn_.ngeom++;
  mjtNum size[3] = {half[0], half[1], half[2]}, p[3] = {pos[0], pos[1], pos[2]}, mat[9];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) mat[3 * r + c] = rot(r, c);
  }
  mjv_initGeom(g, type, size, p, mat, rgba);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
}

void Renderer::Draw(const Overlay& overlay) {
  const std::set<int> red(overlay.red_geoms.begin(), overlay.red_geoms.end());
  for (int i = 0; i < scn_.ngeom; ++i) {
    mjvGeom& g = scn_.geoms[i];
    if (g.objtype != mjOBJ_GEOM || g.objid < 0) continue;
    if (red.count(g.objid)) {
      std::memcpy(g.rgba, kContact, sizeof kContact);
    } else if (scene_->geom_role(g.objid) == GeomRole::kEnvironment &&
               model_->geom_type[g.objid] != mjGEOM_PLANE && model_->geom_matid[g.objid] < 0 &&
               IsDefaultGrey(model_->geom_rgba + 4 * g.objid)) {
      std::memcpy(g.rgba, kObstacle, sizeof kObstacle);  // obstacles the model left grey
    }
  }
  for (const Overlay::Ghost& ghost : overlay.ghosts) {
    mju_copy(ghost_->qpos, model_->qpos0, model_->nq);
    scene_->SetArmQpos(ghost.q, ghost_->qpos);
    mj_kinematics(model_.get(), ghost_.get());
    const int first = scn_.ngeom;
    mjv_addGeoms(model_.get(), ghost_.get(), &opt_, &pert_, mjCAT_DYNAMIC, &scn_);
    int kept = first;
    for (int i = first; i < scn_.ngeom; ++i) {
      mjvGeom g = scn_.geoms[i];
      if (g.objtype != mjOBJ_GEOM || scene_->geom_role(g.objid) != GeomRole::kArm) continue;
      g.rgba[3] = ghost.alpha;
      g.transparent = 1;
      g.segid = -1;
      scn_.geoms[kept++] = g;
    }
    scn_.ngeom = kept;
  }
  // The trace: thin capsules in high quality; lines (a few triangles each) otherwise, since a
  // CPU renderer spends most of a frame on hundreds of capsules.
  for (std::size_t i = 1; i < overlay.trace.size(); ++i) {
    if (options_.high_quality) {
      AddGeom(mjGEOM_CAPSULE, overlay.trace[i - 1], overlay.trace[i], 0.004, kTrace);
    } else {
      AddGeom(mjGEOM_LINE, overlay.trace[i - 1], overlay.trace[i], 3.0, kTrace);
    }
  }
  for (const auto& [a, b] : overlay.lines) AddGeom(mjGEOM_LINE, a, b, 1.5, kLine);
  for (const Overlay::TcpMark& mark : overlay.tcp_marks) {
    if (!scene_->has_tcp() || scn_.ngeom >= scn_.maxgeom) break;
    mju_copy(ghost_->qpos, model_->qpos0, model_->nq);
    scene_->SetArmQpos(mark.q, ghost_->qpos);
    mj_kinematics(model_.get(), ghost_.get());
    const Eigen::Vector3d at = scene_->tcp().WorldPoint(ghost_.get());
    // 45 mm: larger than the tool about the TCP (a UR5 wrist is 40 mm in radius), so that it shows.
    const double r = 0.045;
    AddShape(mjGEOM_SPHERE, at, Eigen::Matrix3d::Identity(), Eigen::Vector3d(r, r, r),
             mark.rgba.data());
    mjvGeom& g = scn_.geoms[scn_.ngeom - 1];
    std::snprintf(g.label, sizeof g.label, "%s", mark.label.c_str());
  }
  for (const Overlay::Box& box : overlay.boxes) {
    AddShape(mjGEOM_BOX, box.pos, box.rot, box.half, box.rgba.data());
  }

  const mjrRect viewport = {0, 0, options_.width, options_.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);  // this renderer's buffer (another may share the context)
  mjr_render(viewport, &scn_, &con_);
  mjr_readPixels(flipped_.data(), nullptr, viewport, &con_);
  // MuJoCo's rows come bottom-up.
  const std::size_t row = static_cast<std::size_t>(options_.width) * 3;
  for (int y = 0; y < options_.height; ++y) {
    std::memcpy(image_.rgb.data() + y * row, flipped_.data() + (options_.height - 1 - y) * row,
                row);
  }
}

const Image& Renderer::Render(const JointVector& q, const Overlay& overlay) {
  mju_copy(data_->qpos, model_->qpos0, model_->nq);
  scene_->SetArmQpos(q, data_->qpos);
  mj_kinematics(model_.get(), data_.get());
  mj_camlight(model_.get(), data_.get());
  mjv_updateScene(model_.get(), data_.get(), &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  Draw(overlay);
  return image_;
}

const Image& Renderer::Render(mjData* d, const Overlay& overlay) {
  mjv_updateScene(model_.get(), d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  Draw(overlay);
  return image_;
}

}  // namespace urplan
