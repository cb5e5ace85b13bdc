#include "src/platform/interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace urplan {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

// Lock-free tables the handler can read: a slot is claimed with `used`, filled, then published
// with `ready`.
struct Slot {
  std::atomic<bool> used{false};
  std::atomic<bool> ready{false};
  char path[kPathMax] = {};
};
// Zero-initialised at compile time (no start-up code touches its 256 KiB).
constinit Slot g_slots[kSlots];
std::atomic<int> g_pending{0};
std::atomic<int> g_cooperative{0};

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

void Handler(int sig) {
  const int saved_errno = errno;
  for (Slot& slot : g_slots) {
    if (slot.ready.load()) unlink(slot.path);
  }
  int expected = 0;
  g_pending.compare_exchange_strong(expected, sig);
  if (g_cooperative.load() == 0) {
    // End the way the signal would have: default action, raised again.
    signal(sig, SIG_DFL);
    raise(sig);
  }
  errno = saved_errno;
}

sigset_t InterruptSet() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : kSignals) sigaddset(&set, s);
  return set;
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = Handler;
  sigemptyset(&action.sa_mask);
  for (const int s : kSignals) sigaddset(&action.sa_mask, s);
  action.sa_flags = 0;  // no SA_RESTART: a blocked write returns EINTR and the job can stop
  for (const int s : kSignals) sigaction(s, &action, nullptr);
}

int PendingInterrupt() { return g_pending.load(); }

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("interrupted by ") + (signal == SIGINT    ? "SIGINT"
                                                           : signal == SIGTERM ? "SIGTERM"
                                                           : signal == SIGHUP  ? "SIGHUP"
                                                                               : "a signal")),
      signal_(signal) {}

void ThrowIfInterrupted() {
  if (const int s = PendingInterrupt()) throw Interrupted(s);
}

CooperativeInterrupts::CooperativeInterrupts() { ++g_cooperative; }
CooperativeInterrupts::~CooperativeInterrupts() { --g_cooperative; }

TemporaryRegistration::TemporaryRegistration(const std::string& path) {
  if (path.size() >= kPathMax) return;  // cannot be registered; still removed on errors
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.compare_exchange_strong(expected, true)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].ready.store(true);
      slot_ = i;
      return;
    }
  }
}

TemporaryRegistration::~TemporaryRegistration() {
  if (slot_ < 0) return;
  g_slots[slot_].ready.store(false);
  g_slots[slot_].used.store(false);
}

BlockInterrupts::BlockInterrupts() {
  static_assert(sizeof(sigset_t) <= sizeof saved_);
  const sigset_t set = InterruptSet();
  pthread_sigmask(SIG_BLOCK, &set, reinterpret_cast<sigset_t*>(saved_));
}

BlockInterrupts::~BlockInterrupts() {
  pthread_sigmask(SIG_SETMASK, reinterpret_cast<sigset_t*>(saved_), nullptr);
}

}  // namespace urplan
