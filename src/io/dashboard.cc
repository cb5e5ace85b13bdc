#include "src/io/dashboard.h"

namespace urplan::dashboard {

Client::Client(const std::string& host, int port, double timeout_s)
    : timeout_s_(timeout_s),
      conn_(std::make_unique<TcpConnection>(host, port, DeadlineIn(timeout_s))) {
  welcome_ = Line();
}

Client::Client(const std::string& host, int port, TcpConnection::Deadline deadline)
    : deadline_(deadline), conn_(std::make_unique<TcpConnection>(host, port, deadline)) {
  welcome_ = Line();
}

TcpConnection::Deadline Client::Until() const {
  return deadline_ ? *deadline_ : DeadlineIn(timeout_s_);
}

std::string Client::Line() {
  const auto deadline = Until();
  while (true) {
    const std::size_t end = buffer_.find('\n');
    if (end != std::string::npos) {
      std::string line = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    if (buffer_.size() > 4096) throw NetworkError("the dashboard server sent a line over 4 kB");
    if (!conn_->Receive(&buffer_, deadline)) {
      throw NetworkError("the dashboard server (" + conn_->peer() + ") closed the connection");
    }
  }
}

std::string Client::Command(const std::string& command) {
  conn_->SendAll(command + "\n", Until());
  return Line();
}

}  // namespace urplan::dashboard
