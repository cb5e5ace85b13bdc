#include "src/scene/mujoco_handlers.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace urplan {
namespace {

void Warning(const char* message) { std::fprintf(stderr, "urplan: MuJoCo warning: %s\n", message); }

// MuJoCo cannot continue after an error; C frames cannot be unwound, so report and exit 3.
[[noreturn]] void Error(const char* message) {
  std::fprintf(stderr, "urplan: internal error in MuJoCo: %s\n", message);
  std::fflush(stderr);
  std::_Exit(3);
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = Warning;
    mju_user_error = Error;
  });
}

}  // namespace urplan
