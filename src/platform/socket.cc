#include "src/platform/socket.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace urplan {
namespace {

// Waits until fd is ready for `events` or the deadline passes.
void Wait(int fd, short events, TcpConnection::Deadline deadline, const std::string& what) {
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    const int ms = static_cast<int>(std::clamp<long long>(left.count(), 0, 1 << 30));
    pollfd p{fd, events, 0};
    const int n = poll(&p, 1, ms);
    if (n > 0) return;
    if (n == 0) throw TimeoutError(what + ": timed out");
    if (errno != EINTR) throw NetworkError(what + ": " + std::strerror(errno));
  }
}

}  // namespace

TcpConnection::Deadline DeadlineIn(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(seconds));
}

TcpConnection::TcpConnection(const std::string& host, int port, Deadline deadline)
    : peer_(host + ":" + std::to_string(port)) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  // "[::1]": an IPv6 address in brackets, as URLs write it.
  const std::string name = host.size() >= 2 && host.front() == '[' && host.back() == ']'
                               ? host.substr(1, host.size() - 2)
                               : host;
  if (const int rc = getaddrinfo(name.c_str(), std::to_string(port).c_str(), &hints, &found)) {
    throw NetworkError("cannot resolve host '" + host + "': " + gai_strerror(rc));
  }
  std::string last_error = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd =
        socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (connect(fd, a->ai_addr, a->ai_addrlen) < 0) {
      if (errno != EINPROGRESS) {
        last_error = std::strerror(errno);
        close(fd);
        continue;
      }
      try {
        Wait(fd, POLLOUT, deadline, "cannot connect to " + peer_);
      } catch (const NetworkError&) {
        close(fd);
        freeaddrinfo(found);
        throw;
      }
      int error = 0;
      socklen_t len = sizeof error;
      getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &len);
      if (error != 0) {
        last_error = std::strerror(error);
        close(fd);
        continue;
      }
    }
    fd_ = fd;
    break;
  }
  freeaddrinfo(found);
  if (fd_ < 0) throw NetworkError("cannot connect to " + peer_ + ": " + last_error);
}

TcpConnection::~TcpConnection() {
  if (fd_ >= 0) close(fd_);
}

void TcpConnection::SendAll(std::string_view bytes, Deadline deadline) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    Wait(fd_, POLLOUT, deadline, "sending to " + peer_);
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n < 0) {
      throw NetworkError("sending to " + peer_ + " failed after " + std::to_string(sent) + " of " +
                         std::to_string(bytes.size()) + " bytes: " + std::strerror(errno));
    }
    sent += static_cast<std::size_t>(n);
  }
}

bool TcpConnection::Receive(std::string* out, Deadline deadline) {
  char buf[4096];
  while (true) {
    Wait(fd_, POLLIN, deadline, "waiting for " + peer_);
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n > 0) {
      out->append(buf, static_cast<std::size_t>(n));
      return true;
    }
    if (n == 0) return false;
    if (errno == EAGAIN || errno == EINTR) continue;
    // A peer that closes with our request unread resets the connection instead of ending it
    // (which one arrives is a race): both are the peer closing it.
    if (errno == ECONNRESET) return false;
    throw NetworkError("reading from " + peer_ + ": " + std::strerror(errno));
  }
}

void TcpConnection::ShutdownWrite() { shutdown(fd_, SHUT_WR); }

void TcpConnection::DrainUntilClosed(Deadline deadline) {
  std::string dropped;
  try {
    while (Receive(&dropped, deadline)) dropped.clear();
  } catch (const NetworkError&) {
    // timed out or reset: either way, done
  }
}

}  // namespace urplan
