#pragma once
// Client side of the control socket (bikesimctl, tests): connect, send one request line, read one response
// line.
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

class ControlClient {
 public:
  // kMissing: no socket file; kConnectionRefused: the file exists but nobody listens (daemon dead);
  // kPermission: not allowed (not in group bikesim).
  [[nodiscard]] static Result<ControlClient> connect(const std::string& socket_path);

  ControlClient(ControlClient&& other) noexcept;
  ControlClient& operator=(ControlClient&& other) noexcept;
  ControlClient(const ControlClient&) = delete;
  ControlClient& operator=(const ControlClient&) = delete;
  ~ControlClient();

  // Sends `line` + '\n' as is (no validation: tests send malformed lines with it) and waits for one response
  // line. Control commands answer when the loop has decided them (applied / no change / rejected).
  [[nodiscard]] Result<std::string> request_line(const std::string& line,
                                                 std::chrono::milliseconds timeout = std::chrono::seconds(2));
  // Sends one request line and does not wait for its reply.
  [[nodiscard]] Result<void> send_only(const nlohmann::json& request);
  // The next reply line, parsed, if one arrives within `timeout` (nullopt: none yet). For clients that keep
  // several commands in flight (replies carry the request's "id").
  [[nodiscard]] Result<std::optional<nlohmann::json>> receive(std::chrono::milliseconds timeout);
  // request_line(request.dump()) parsed as JSON.
  [[nodiscard]] Result<nlohmann::json> request(const nlohmann::json& request,
                                               std::chrono::milliseconds timeout = std::chrono::seconds(2));

 private:
  ControlClient() = default;
  [[nodiscard]] Result<void> send_line(const std::string& line);
  [[nodiscard]] Result<std::optional<std::string>> read_line(std::chrono::milliseconds timeout);
  int fd_ = -1;
  std::string path_;
  std::string pending_;  // bytes received after the last response line
};

}  // namespace bikesim::ipc
