// SIGINT, SIGTERM and SIGHUP without half-written output. Temporary files made for an atomic
// write are registered here; when a signal arrives the handler deletes them, and then either
// ends the process by the signal (the default: the output was never renamed into place, so none
// exists) or, inside a CooperativeInterrupts scope, only records the signal so that a long job
// (playback) can stop at its next frame and remove what it has written so far.
#pragma once

#include <stdexcept>
#include <string>

namespace urplan {

// Installs the handlers (once, at start-up).
void InstallInterruptHandlers();

// The signal received so far, or 0.
int PendingInterrupt();

// Thrown by a cooperative job that stopped for a signal; the process exits 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Throws Interrupted when a signal is pending.
void ThrowIfInterrupted();

// While one exists the handler only records signals (and deletes registered temporaries).
class CooperativeInterrupts {
 public:
  CooperativeInterrupts();
  ~CooperativeInterrupts();
  CooperativeInterrupts(const CooperativeInterrupts&) = delete;
  CooperativeInterrupts& operator=(const CooperativeInterrupts&) = delete;
};

// A path the handler deletes if a signal arrives while it is registered. Creating the file and
// registering it happen with the signals blocked (see BlockInterrupts), so none is missed.
class TemporaryRegistration {
 public:
  explicit TemporaryRegistration(const std::string& path);
  ~TemporaryRegistration();
  TemporaryRegistration(const TemporaryRegistration&) = delete;
  TemporaryRegistration& operator=(const TemporaryRegistration&) = delete;

 private:
  int slot_ = -1;
};

// Blocks SIGINT, SIGTERM and SIGHUP in this thread for its lifetime.
class BlockInterrupts {
 public:
  BlockInterrupts();
  ~BlockInterrupts();
  BlockInterrupts(const BlockInterrupts&) = delete;
  BlockInterrupts& operator=(const BlockInterrupts&) = delete;

 private:
  unsigned char saved_[128];  // the thread's previous sigset_t
};

}  // namespace urplan
