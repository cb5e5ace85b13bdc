#include "tests/test_util.h"

#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace urplan::testing {

std::string SourcePath(const std::string& relative) {
  return (std::filesystem::path(URPLAN_SOURCE_DIR) / relative).string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ReadSource(const std::string& relative) { return ReadFile(SourcePath(relative)); }

int CaseCount(const char* env, int plain, int sanitized) {
  if (const char* value = std::getenv(env)) return std::atoi(value);
#ifdef URPLAN_SANITIZED
  (void)plain;
  return sanitized;
#else
  (void)sanitized;
  return plain;
#endif
}

std::string SharedModel(const std::string& relative) {
  const auto path =
      std::filesystem::path(URPLAN_SOURCE_DIR) / ".." / "shared" / "models" / relative;
  return std::filesystem::exists(path) ? path.lexically_normal().string() : "";
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("urplan_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string TempDir::Write(const std::string& name, const std::string& text) const {
  const auto file = path_ / name;
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
  return file.string();
}

namespace {}  // namespace

CliProcess::CliProcess(const std::vector<std::string>& args) {
  const auto out_path = dir_.path() / "stdout", err_path = dir_.path() / "stderr";
  pid_ = fork();
  if (pid_ == 0) {
    FILE* out = std::freopen(out_path.c_str(), "w", stdout);
    FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    if (!out || !err) _exit(127);
    std::vector<char*> argv;
    std::string binary = URPLAN_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
}

CliProcess::~CliProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    Wait();
  }
}

void CliProcess::Signal(int signal) { kill(pid_, signal); }

CliResult CliProcess::Wait() {
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = ReadFile(dir_.path() / "stdout");
  result.err = ReadFile(dir_.path() / "stderr");
  return result;
}

bool CliProcess::Exited() const {
  siginfo_t info{};
  return pid_ > 0 && waitid(P_PID, pid_, &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid_;
}

std::string CliProcess::Stderr() const { return ReadFile(dir_.path() / "stderr"); }

CliResult RunCli(const std::vector<std::string>& args) { return CliProcess(args).Wait(); }

int AcceptWithin(int listen_fd, int wait_ms) {
  pollfd p{listen_fd, POLLIN, 0};
  if (poll(&p, 1, wait_ms) <= 0) return -1;
  return accept(listen_fd, nullptr, nullptr);
}

LoopbackListener::LoopbackListener() {
  fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_EQ(listen(fd_, 4), 0);
  socklen_t len = sizeof addr;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

LoopbackListener::~LoopbackListener() { close(fd_); }

std::future<std::optional<std::string>> LoopbackListener::Receive(int wait_ms) {
  return std::async(std::launch::async, [fd = fd_, wait_ms]() -> std::optional<std::string> {
    const int c = AcceptWithin(fd, wait_ms);
    if (c < 0) return std::nullopt;
    std::string bytes;
    char buf[4096];
    ssize_t n;
    while ((n = read(c, buf, sizeof buf)) > 0) bytes.append(buf, static_cast<std::size_t>(n));
    close(c);
    return bytes;
  });
}

bool LoopbackListener::Pending() const {
  pollfd p{fd_, POLLIN, 0};
  return poll(&p, 1, 0) > 0;
}

}  // namespace urplan::testing
