#include "src/model/mujoco_handlers.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <mutex>

namespace urplan {
namespace {

void Warning(const char* message) { std::fprintf(stderr, "urplan: MuJoCo warning: %s\n", message); }

// Must not return (see the header): MuJoCo would carry on after the error.
[[noreturn]] void Error(const char* message) { throw MujocoError(message); }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = Warning;
    mju_user_error = Error;
  });
}

}  // namespace urplan
