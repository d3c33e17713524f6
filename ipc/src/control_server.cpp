#include "bikesim/ipc/control_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <pthread.h>

#include <cerrno>
#include <exception>
#include <cstring>
#include <vector>

#include "posix_util.hpp"

namespace bikesim::ipc {

namespace {

constexpr std::size_t kMaxPendingOutputBytes = 1 << 20;  // a client that never reads is dropped

struct Client {
  int fd = -1;
  std::string in;
  std::string out;
  bool discarding = false;  // inside an overlong line: drop bytes until the next '\n'
  PeerCredentials peer;
};

bool make_address(const std::string& path, sockaddr_un& addr) {
  std::memset(&addr, 0, sizeof(addr));
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) return false;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return true;
}

}  // namespace

ControlServer::ControlServer(ControlServerOptions options, CommandQueue& to_loop, StatusProvider status,
                             ShutdownCallback on_shutdown)
    : options_(std::move(options)),
      to_loop_(to_loop),
      status_(std::move(status)),
      on_shutdown_(std::move(on_shutdown)) {}

ControlServer::~ControlServer() { stop(); }

PeerCredentials ControlServer::last_peer() const noexcept {
  return {peer_pid_.load(std::memory_order_relaxed), peer_uid_.load(std::memory_order_relaxed),
          peer_gid_.load(std::memory_order_relaxed)};
}

Result<void> ControlServer::start() {
  if (running()) return Error{ErrorCode::kInvalidArgument, "control server already running"};
  const std::string& path = options_.socket_path;
  sockaddr_un addr{};
  if (!make_address(path, addr)) {
    return Error{ErrorCode::kInvalidArgument,
                 "control socket path \"" + path + "\" must be 1.." + std::to_string(sizeof(addr.sun_path) - 1) +
                     " bytes"};
  }
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      return Error{ErrorCode::kInvalidArgument, "control socket path " + path + " exists and is not a socket"};
    }
    const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool answered = probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    if (probe >= 0) close(probe);
    if (answered) {
      return Error{ErrorCode::kInUse, "control socket " + path + " is served by another process (another bikesimd?)"};
    }
    spdlog::warn("control socket {}: removing the stale socket file", path);
    if (unlink(path.c_str()) != 0 && errno != ENOENT) {
      return Error{ErrorCode::kIo, detail::errno_message("cannot remove stale control socket", path, errno)};
    }
  }
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return Error{ErrorCode::kIo, detail::errno_message("cannot create control socket", path, errno)};
  auto fail = [&](const std::string& what) -> Error {
    const int err = errno;
    close(fd);
    return Error{err == EACCES || err == EPERM ? ErrorCode::kPermission : ErrorCode::kIo,
                 detail::errno_message(what, path, err)};
  };
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) return fail("cannot bind control socket");
  if (chmod(path.c_str(), options_.mode) != 0) {
    unlink(path.c_str());
    return fail("cannot chmod control socket");
  }
  if (const auto gid = detail::group_id(options_.group)) {
    if (chown(path.c_str(), static_cast<uid_t>(-1), *gid) != 0) {
      spdlog::warn("control socket {}: cannot give it to group {}: {}", path, options_.group, std::strerror(errno));
    }
  }
  if (listen(fd, 16) != 0) {
    unlink(path.c_str());
    return fail("cannot listen on control socket");
  }
  if (lstat(path.c_str(), &st) == 0) inode_ = st.st_ino;
  wake_fd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    unlink(path.c_str());
    return fail("cannot create eventfd for control socket");
  }
  listen_fd_ = fd;
  thread_ = std::thread([this] { run(); });
  spdlog::info("control socket listening on {}", path);
  return {};
}

void ControlServer::stop() {
  if (!thread_.joinable()) return;
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = write(wake_fd_, &one, sizeof(one));
  thread_.join();
  close(listen_fd_);
  close(wake_fd_);
  listen_fd_ = wake_fd_ = -1;
  struct stat st {};
  if (lstat(options_.socket_path.c_str(), &st) == 0 && st.st_ino == inode_) unlink(options_.socket_path.c_str());
}

std::string ControlServer::handle_line(std::string_view line) {
  // Nothing may escape the server thread (std::terminate would take the daemon, and the motor, down uncleanly).
  try {
    return handle_line_unchecked(line);
  } catch (const std::exception& e) {
    spdlog::error("control: internal error while handling a request: {}", e.what());
    return error_response(std::string("internal error: ") + e.what());
  }
}

std::string ControlServer::handle_line_unchecked(std::string_view line) {
  auto parsed = parse_control_request(line, options_.limits);
  if (!parsed) return error_response(parsed.error().message);
  if (parsed->is_status) {
    nlohmann::json j = status_ ? status_() : nlohmann::json::object();
    j["ok"] = true;
    return j.dump();
  }
  ControlCommand command = parsed->command;
  command.seq = seq_.load(std::memory_order_relaxed) + 1;
  if (!to_loop_.try_push(command)) {
    return error_response("command queue is full (the loop is not taking commands); try again");
  }
  seq_.store(command.seq, std::memory_order_relaxed);
  if (command.kind == CommandKind::kShutdown && on_shutdown_) on_shutdown_();
  return nlohmann::json{{"ok", true}, {"cmd", std::string(to_string(command.kind))}, {"seq", command.seq}}.dump();
}

void ControlServer::run() {
  pthread_setname_np(pthread_self(), "bikesim-ctl");
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  char buffer[4096];
  for (;;) {
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    for (const auto& c : clients) {
      fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
    }
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      spdlog::error("control socket: poll failed: {}", std::strerror(errno));
      break;
    }
    if (fds[0].revents != 0) break;  // stop()
    if (fds[1].revents & POLLIN) {
      for (;;) {
        const int cfd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (cfd < 0) break;
        connections_.fetch_add(1, std::memory_order_relaxed);
        Client c;
        c.fd = cfd;
        ucred cred{};
        socklen_t len = sizeof(cred);
        if (getsockopt(cfd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
          c.peer = {cred.pid, cred.uid, cred.gid};
          peer_pid_.store(cred.pid, std::memory_order_relaxed);
          peer_uid_.store(cred.uid, std::memory_order_relaxed);
          peer_gid_.store(cred.gid, std::memory_order_relaxed);
        }
        if (clients.size() >= options_.max_clients) {
          const std::string msg = error_response("too many control connections (limit " +
                                                 std::to_string(options_.max_clients) + ")") + "\n";
          [[maybe_unused]] const auto n = send(cfd, msg.data(), msg.size(), MSG_NOSIGNAL);
          close(cfd);
          spdlog::warn("control: refused client pid {} uid {}: too many connections", c.peer.pid, c.peer.uid);
          continue;
        }
        spdlog::info("control: client connected (pid {}, uid {}, gid {})", c.peer.pid, c.peer.uid, c.peer.gid);
        clients.push_back(std::move(c));
      }
    }
    // Clients (indices shifted by the two fixed entries). New clients appended above were not polled yet.
    const std::size_t polled = fds.size() - 2;
    for (std::size_t i = 0; i < polled; ++i) {
      Client& c = clients[i];
      const short rev = fds[i + 2].revents;
      bool close_it = (rev & (POLLERR | POLLNVAL)) != 0;
      if (!close_it && (rev & (POLLIN | POLLHUP))) {
        const ssize_t n = recv(c.fd, buffer, sizeof(buffer), 0);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
          close_it = true;
        } else if (n > 0) {
          for (ssize_t b = 0; b < n; ++b) {
            const char ch = buffer[b];
            if (ch == '\n') {
              if (!c.discarding) c.out += handle_line(c.in) + "\n";
              c.in.clear();
              c.discarding = false;
            } else if (!c.discarding) {
              c.in.push_back(ch);
              if (c.in.size() > options_.max_line_bytes) {
                c.out += error_response("request line longer than " + std::to_string(options_.max_line_bytes) +
                                        " bytes; discarded up to the next newline") +
                         "\n";
                c.in.clear();
                c.discarding = true;
              }
            }
          }
        }
      }
      if (!close_it && !c.out.empty()) {
        const ssize_t n = send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) {
          c.out.erase(0, static_cast<std::size_t>(n));
        } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
          close_it = true;
        }
        if (c.out.size() > kMaxPendingOutputBytes) close_it = true;
      }
      if (close_it) {
        close(c.fd);
        c.fd = -1;
      }
    }
    std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
  }
  for (auto& c : clients) close(c.fd);
}

}  // namespace bikesim::ipc
