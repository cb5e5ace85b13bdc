// Routes MuJoCo's warnings and errors to urplan instead of MuJoCo's defaults (stdout,
// MUJOCO_LOG.TXT in the working folder, and for an error a wait for Enter and exit(1)).
//
// Warnings go to stderr. An error throws MujocoError. Why, and not the process ending (what
// urplan did before: _Exit(3), which a library, soon with Python bindings, must not do):
// - The handler must not return. In MuJoCo 2.2.2 mju_error tail-calls it (a thread-local handler
//   that MuJoCo's model compiler installs while it compiles, else mju_user_error); when it
//   returns, the engine code that raised the error carries on with what it refused
//   (mj_stackAlloc then hands out memory past the end of the stack).
// - So it either ends the process, longjmps (skipping the destructors of every C++ frame
//   between the call into MuJoCo and the setjmp) or throws. Throwing through MuJoCo's C frames is
//   what MuJoCo's own compiler does (its thread-local handler throws mjCError, "engine error:
//   ..."), and it works: libmujoco.so 2.2.2 has unwind tables (an .eh_frame entry for every
//   exported function); tests/mujoco_handlers_test.cc throws out of mj_stackAlloc and out of
//   mj_forward's constraint solver.
// What a MujocoError leaves behind:
// - The C frames it crossed run no cleanup: the mjData of the failed call keeps the stack marks
//   and half-written outputs of that call. Discard it (or mj_resetData it) before using it again;
//   the mjModel is not written by the engine calls urplan makes.
// - It reaches the caller wherever the caller can catch it: on the thread that called MuJoCo
//   (worker threads must pass it on, as src/app/bench_runs.cc does). Raised inside a destructor or
//   any other noexcept frame it ends the process through std::terminate: urplan makes no MuJoCo
//   call there that can raise one (freeing cannot).
// The command line catches it in cli/main.cc: "internal error in MuJoCo: ..." on stderr, exit 3.
#pragma once

#include <stdexcept>
#include <string>

namespace urplan {

// An error MuJoCo's engine raised (mju_error) at run time: a buffer too small for the state
// reached (its stack), memory that cannot be allocated. Errors in a model are load errors
// instead (MuJoCo's compiler catches its own). what() is MuJoCo's message.
class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& message) : std::runtime_error(message) {}
};

// Installs the handlers once per process (Scene::Load does); safe to call from any thread.
void InstallMujocoHandlers();

}  // namespace urplan
