#include "src/io/robot_api.h"

#include <cctype>
#include <charconv>
#include <nlohmann/json.hpp>

namespace urplan::robot_api {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The body of a chunked transfer: hex size lines, each chunk, a zero-size chunk last.
std::string Unchunk(const std::string& raw, const std::string& peer) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t eol = raw.find("\r\n", at);
    if (eol == std::string::npos) throw NetworkError(peer + ": a chunked body cut short");
    std::size_t size = 0;
    const auto [end, ec] = std::from_chars(raw.data() + at, raw.data() + eol, size, 16);
    if (ec != std::errc()) throw NetworkError(peer + ": a chunk size that is not hex");
    (void)end;
    at = eol + 2;
    if (size == 0) return out;
    if (raw.size() < at + size) throw NetworkError(peer + ": a chunk cut short");
    out.append(raw, at, size);
    at += size + 2;
  }
}

}  // namespace

Reply Request(const std::string& host, int port, const std::string& method, const std::string& path,
              const std::string& json_body, double timeout_s) {
  const auto deadline = DeadlineIn(timeout_s);
  TcpConnection conn(host, port, deadline);
  const std::string host_header =
      host.find(':') != std::string::npos && host.front() != '[' ? "[" + host + "]" : host;
  std::string request = method + " " + kBase + path + " HTTP/1.1\r\nHost: " + host_header +
                        "\r\nAccept: application/json\r\nConnection: close\r\n";
  if (!json_body.empty() || method == "PUT" || method == "POST") {
    request +=
        "Content-Type: application/json\r\nContent-Length: " + std::to_string(json_body.size()) +
        "\r\n";
  }
  request += "\r\n" + json_body;
  conn.SendAll(request, deadline);
  std::string raw;
  std::size_t head_end = std::string::npos;
  long long length = -1;
  bool chunked = false;
  Reply reply;
  while (true) {
    const bool open = conn.Receive(&raw, deadline);
    if (raw.size() > (1u << 20)) throw NetworkError(conn.peer() + ": a reply over 1 MB");
    if (head_end == std::string::npos && (head_end = raw.find("\r\n\r\n")) != std::string::npos) {
      const std::string head = raw.substr(0, head_end);
      // "HTTP/1.1 200 OK"
      if (head.rfind("HTTP/1.", 0) != 0 || head.size() < 12) {
        throw NetworkError(conn.peer() + ": not an HTTP reply");
      }
      const auto [e, ec] = std::from_chars(head.data() + 9, head.data() + 12, reply.status);
      if (ec != std::errc() || e != head.data() + 12) {
        throw NetworkError(conn.peer() + ": an HTTP reply without a status");
      }
      std::size_t line = head.find("\r\n");
      while (line != std::string::npos) {
        const std::size_t next = head.find("\r\n", line + 2);
        const std::string field = Lower(
            head.substr(line + 2, next == std::string::npos ? std::string::npos : next - line - 2));
        if (field.rfind("content-length:", 0) == 0) length = std::atoll(field.c_str() + 15);
        if (field.rfind("transfer-encoding:", 0) == 0 && field.find("chunked") != std::string::npos)
          chunked = true;
        line = next;
      }
    }
    if (head_end != std::string::npos) {
      // 1xx, 204 and 304 have no body (RFC 9112, 6.3).
      if (reply.status < 200 || reply.status == 204 || reply.status == 304) return reply;
      const std::size_t have = raw.size() - head_end - 4;
      if (!chunked && length >= 0 && have >= static_cast<std::size_t>(length)) {
        reply.body = raw.substr(head_end + 4, static_cast<std::size_t>(length));
        return reply;
      }
      if (chunked) {
        // Complete once the chunks decode to the last, zero-size one.
        try {
          reply.body = Unchunk(raw.substr(head_end + 4), conn.peer());
          return reply;
        } catch (const NetworkError&) {
          if (!open) throw;
        }
      }
    }
    if (!open) {
      if (head_end == std::string::npos)
        throw NetworkError(conn.peer() + ": closed before replying");
      if (length >= 0) throw NetworkError(conn.peer() + ": closed before the whole reply");
      reply.body = raw.substr(head_end + 4);  // no length: the body ends with the connection
      return reply;
    }
  }
}

std::string ControlMode(const std::string& host, int port, double timeout_s) {
  const Reply r = Request(host, port, "GET", "/system/v1/controlmode", "", timeout_s);
  if (!r.ok()) {
    throw NetworkError("the Robot API answered " + std::to_string(r.status) +
                       " to GET /system/v1/controlmode");
  }
  try {
    const nlohmann::json doc = nlohmann::json::parse(r.body);
    if (doc.is_object() && doc.contains("mode") && doc["mode"].is_string()) return doc["mode"];
  } catch (const nlohmann::json::exception&) {
  }
  throw NetworkError("the Robot API's control mode is not {\"mode\": ...}: " +
                     r.body.substr(0, 80));
}

std::string StopProgram(const std::string& host, int port, double timeout_s) {
  try {
    const Reply r =
        Request(host, port, "PUT", "/program/v1/state", R"({"action": "stop"})", timeout_s);
    if (r.ok()) return "";
    return "the Robot API answered " + std::to_string(r.status) + " to the stop";
  } catch (const NetworkError& e) {
    return e.what();
  }
}

bool HasStop(unsigned major, unsigned minor) { return major > 10 || (major == 10 && minor >= 11); }
bool HasControlMode(unsigned major, unsigned minor) {
  return major > 10 || (major == 10 && minor >= 12);
}

}  // namespace urplan::robot_api
