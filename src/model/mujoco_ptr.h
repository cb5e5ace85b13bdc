// Owners for MuJoCo's mjModel and mjData: std::unique_ptr with deleters that call mj_deleteModel
// and mj_deleteData, so that an early return or an exception (a constructor that throws runs no
// destructor) frees them. The only place urplan calls mj_delete*.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

namespace urplan {

struct ModelDeleter {
  bool view = false;  // a ViewOfModel: only the struct is ours
  void operator()(mjModel* m) const {
    if (view) {
      delete m;
    } else {
      mj_deleteModel(m);
    }
  }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// mj_makeData: all of the model's buffers (an mjData of a default-sized model is megabytes;
// Scene::query_model() makes small ones).
inline DataPtr MakeData(const mjModel* m) { return DataPtr(mj_makeData(m)); }

// mj_copyModel into a new model.
inline ModelPtr CopyModel(const mjModel* m) { return ModelPtr(mj_copyModel(nullptr, m)); }

// A copy of m's struct that shares all of m's arrays (m must outlive it; a write to an array is
// seen by both): sizes such as nstack can differ without copying megabytes of textures.
inline ModelPtr ViewOfModel(const mjModel* m) {
  return ModelPtr(new mjModel(*m), ModelDeleter{true});
}

}  // namespace urplan
