#include "bikesim/ipc/control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "posix_util.hpp"

namespace bikesim::ipc {

Result<ControlClient> ControlClient::connect(const std::string& socket_path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.empty() || socket_path.size() >= sizeof(addr.sun_path)) {
    return Error{ErrorCode::kInvalidArgument,
                 "control socket path \"" + socket_path + "\" is too long or empty"};
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0)
    return Error{ErrorCode::kIo, detail::errno_message("cannot create socket for", socket_path, errno)};
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int err = errno;
    close(fd);
    switch (err) {
      case ENOENT:
        return Error{ErrorCode::kMissing,
                     "control socket " + socket_path + " does not exist: is bikesimd running?"};
      case ECONNREFUSED:
        return Error{ErrorCode::kConnectionRefused,
                     "control socket " + socket_path + " refused the connection: bikesimd is not running"};
      case EACCES:
      case EPERM:
        return Error{ErrorCode::kPermission, detail::errno_message("cannot connect to", socket_path, err) +
                                                 " (control needs membership in group bikesim)"};
      default: return Error{ErrorCode::kIo, detail::errno_message("cannot connect to", socket_path, err)};
    }
  }
  ControlClient c;
  c.fd_ = fd;
  c.path_ = socket_path;
  return c;
}

ControlClient::ControlClient(ControlClient&& other) noexcept { *this = std::move(other); }

ControlClient& ControlClient::operator=(ControlClient&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    pending_ = std::move(other.pending_);
  }
  return *this;
}

ControlClient::~ControlClient() {
  if (fd_ >= 0) close(fd_);
}

Result<void> ControlClient::send_line(const std::string& line) {
  const std::string out = line + "\n";
  std::size_t sent = 0;
  while (sent < out.size()) {
    const ssize_t n = send(fd_, out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error{ErrorCode::kIo, detail::errno_message("cannot send to", path_, errno)};
    }
    sent += static_cast<std::size_t>(n);
  }
  return {};
}

Result<void> ControlClient::send_only(const nlohmann::json& request) { return send_line(request.dump()); }

Result<std::string> ControlClient::request_line(const std::string& line, std::chrono::milliseconds timeout) {
  if (auto sent = send_line(line); !sent) return sent.error();
  auto got = read_line(timeout);
  if (!got) return got.error();
  if (!got.value()) {
    return Error{ErrorCode::kIo,
                 "no answer from " + path_ + " within " + std::to_string(timeout.count()) + " ms"};
  }
  return std::move(*got.value());
}

Result<std::optional<std::string>> ControlClient::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buffer[4096];
  for (;;) {
    if (const auto nl = pending_.find('\n'); nl != std::string::npos) {
      std::string response = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      return std::optional<std::string>(std::move(response));
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() < 0) return std::optional<std::string>{};
    pollfd p{fd_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno != EINTR)
      return Error{ErrorCode::kIo, detail::errno_message("poll failed on", path_, errno)};
    if (r == 0 && left.count() == 0) return std::optional<std::string>{};
    if (r <= 0) continue;
    const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
    if (n == 0) return Error{ErrorCode::kIo, "control socket " + path_ + " closed the connection"};
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error{ErrorCode::kIo, detail::errno_message("cannot read from", path_, errno)};
    }
    pending_.append(buffer, static_cast<std::size_t>(n));
  }
}

Result<std::optional<nlohmann::json>> ControlClient::receive(std::chrono::milliseconds timeout) {
  auto line = read_line(timeout);
  if (!line) return line.error();
  if (!line.value()) return std::optional<nlohmann::json>{};
  auto j = nlohmann::json::parse(*line.value(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return Error{ErrorCode::kIo,
                 "control socket " + path_ +
                     " answered with something that is not a JSON object: " + line.value()->substr(0, 200)};
  }
  return std::optional<nlohmann::json>(std::move(j));
}

Result<nlohmann::json> ControlClient::request(const nlohmann::json& request,
                                              std::chrono::milliseconds timeout) {
  auto line = request_line(request.dump(), timeout);
  if (!line) return line.error();
  auto j = nlohmann::json::parse(line.value(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return Error{ErrorCode::kIo, "control socket " + path_ +
                                     " answered with something that is not a JSON object: " + line.value()};
  }
  return j;
}

}  // namespace bikesim::ipc
