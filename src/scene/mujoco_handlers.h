// Routes MuJoCo's warnings and errors to stderr instead of stdout and MUJOCO_LOG.TXT.
#pragma once

namespace urplan {

// Installs the handlers once per process; safe to call from any thread.
void InstallMujocoHandlers();

}  // namespace urplan
