// A TCP client connection with deadlines: what `urplan send` and `urplan status` use to talk to
// a UR controller (the secondary interface, RTDE). Every failure is a NetworkError naming the
// peer.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>
#include <string_view>

namespace urplan {

// The peer cannot be reached, timed out, or the transfer failed.
class NetworkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The deadline passed.
class TimeoutError : public NetworkError {
 public:
  using NetworkError::NetworkError;
};

class TcpConnection {
 public:
  using Deadline = std::chrono::steady_clock::time_point;
  // Connects to host:port by the deadline (every address the name resolves to, in turn).
  TcpConnection(const std::string& host, int port, Deadline deadline);
  ~TcpConnection();
  TcpConnection(const TcpConnection&) = delete;
  TcpConnection& operator=(const TcpConnection&) = delete;

  // Sends every byte by the deadline.
  void SendAll(std::string_view bytes, Deadline deadline);
  // Appends what arrives (at least one byte) to `out`; false when the peer closed the connection
  // (an end of file, or a reset: a peer that closes with bytes of ours unread resets it).
  bool Receive(std::string* out, Deadline deadline);
  // No more bytes from us (the peer reads an end of file).
  void ShutdownWrite();
  // Reads and drops what the peer sends until it closes or the deadline passes: closing a socket
  // with unread bytes resets the connection, which may drop what the peer has not read yet.
  void DrainUntilClosed(Deadline deadline);
  const std::string& peer() const { return peer_; }  // "host:port"

 private:
  int fd_ = -1;
  std::string peer_;
};

// A deadline `seconds` from now.
TcpConnection::Deadline DeadlineIn(double seconds);

}  // namespace urplan
