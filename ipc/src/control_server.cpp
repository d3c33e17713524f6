#include "bikesim/ipc/control_server.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <optional>
#include <vector>

#include "bikesim/ipc/clock.hpp"
#include "connection_state.hpp"
#include "posix_util.hpp"

namespace bikesim::ipc {

namespace {

constexpr std::size_t kMaxPendingOutputBytes = 1 << 20;  // a client that never reads is dropped
constexpr int kMaxAcceptsPerWake = 64;

bool make_address(const std::string& path, sockaddr_un& addr) {
  std::memset(&addr, 0, sizeof(addr));
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) return false;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return true;
}

// A rejection the server decides (deadline passed, too many waiting, stopping): no cycle (the loop never
// decided it), no seq when none was given yet, and the request's at_cycle when it had one.
nlohmann::json server_rejection(CommandKind kind, const CommandOutcome& outcome, const nlohmann::json& id,
                                const nlohmann::json& at_cycle) {
  nlohmann::json j = outcome_response(kind, outcome, id);
  j.erase("cycle");
  if (outcome.seq == 0) j.erase("seq");
  if (!at_cycle.is_null()) j["at_cycle"] = at_cycle;
  return j;
}

}  // namespace

namespace detail {

struct Client {
  int fd = -1;
  std::string in;
  std::string out;
  bool discarding = false;  // inside an overlong line: drop bytes until the next '\n'
  PeerCredentials peer;
  Slot slot;  // the connection policy's record (regular or probation, idle deadline)
};

}  // namespace detail

using detail::Client;
using detail::Clock;

ControlServer::ControlServer(ControlServerOptions options, CommandQueue& to_loop, StatusProvider status,
                             ShutdownCallback on_shutdown, OutcomeQueue* from_loop)
    : options_(std::move(options)),
      to_loop_(to_loop),
      from_loop_(from_loop),
      status_(std::move(status)),
      on_shutdown_(std::move(on_shutdown)),
      conn_(std::make_unique<detail::ConnectionState>(options_)) {
  // The status answer also reports the connection counters and limits (under "control").
  status_ = [inner = std::move(status_), this] {
    nlohmann::json j = inner ? inner() : nlohmann::json::object();
    j["control"] = conn_->status_json();
    return j;
  };
}

ControlServer::~ControlServer() { stop(); }

ControlCounters ControlServer::counters() const noexcept { return conn_->snapshot(); }

PeerCredentials ControlServer::last_peer() const noexcept {
  return {peer_pid_.load(std::memory_order_relaxed), peer_uid_.load(std::memory_order_relaxed),
          peer_gid_.load(std::memory_order_relaxed)};
}

Result<void> ControlServer::start() {
  if (running()) return Error{ErrorCode::kInvalidArgument, "control server already running"};
  const std::string& path = options_.socket_path;
  sockaddr_un addr{};
  if (!make_address(path, addr)) {
    return Error{ErrorCode::kInvalidArgument, "control socket path \"" + path + "\" must be 1.." +
                                                  std::to_string(sizeof(addr.sun_path) - 1) + " bytes"};
  }
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      return Error{ErrorCode::kInvalidArgument,
                   "control socket path " + path + " exists and is not a socket"};
    }
    const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool answered =
        probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    if (probe >= 0) close(probe);
    if (answered) {
      return Error{ErrorCode::kInUse,
                   "control socket " + path + " is served by another process (another bikesimd?)"};
    }
    spdlog::warn("control socket {}: removing the stale socket file", path);
    if (unlink(path.c_str()) != 0 && errno != ENOENT) {
      return Error{ErrorCode::kIo, detail::errno_message("cannot remove stale control socket", path, errno)};
    }
  }
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0)
    return Error{ErrorCode::kIo, detail::errno_message("cannot create control socket", path, errno)};
  auto fail = [&](const std::string& what) -> Error {
    const int err = errno;
    close(fd);
    return Error{err == EACCES || err == EPERM ? ErrorCode::kPermission : ErrorCode::kIo,
                 detail::errno_message(what, path, err)};
  };
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0)
    return fail("cannot bind control socket");
  if (chmod(path.c_str(), options_.mode) != 0) {
    unlink(path.c_str());
    return fail("cannot chmod control socket");
  }
  if (const auto gid = detail::group_id(options_.group)) {
    if (chown(path.c_str(), static_cast<uid_t>(-1), *gid) != 0) {
      spdlog::warn("control socket {}: cannot give it to group {}: {}", path, options_.group,
                   std::strerror(errno));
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
  if (!conn_->spare.acquire()) {
    spdlog::warn(
        "control socket {}: cannot hold a spare descriptor ({}): when descriptors run out, waiting clients "
        "are not told why",
        path, std::strerror(errno));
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
  if (lstat(options_.socket_path.c_str(), &st) == 0 && st.st_ino == inode_)
    unlink(options_.socket_path.c_str());
}

std::string ControlServer::handle_line(std::string_view line, int client_fd) {
  // Nothing may escape the server thread (std::terminate would take the daemon, and the motor, down
  // uncleanly).
  try {
    return handle_line_unchecked(line, client_fd);
  } catch (const std::exception& e) {
    spdlog::error("control: internal error while handling a request: {}", e.what());
    return error_response(std::string("internal error: ") + e.what());
  }
}

std::string ControlServer::handle_line_unchecked(std::string_view line, int client_fd) {
  auto parsed = parse_control_request(line, options_.limits);
  if (!parsed) return error_response(parsed.error().message);
  if (parsed->is_status) {
    nlohmann::json j = status_ ? status_() : nlohmann::json::object();
    j["ok"] = true;
    if (!parsed->id.is_null()) j["id"] = parsed->id;
    return j.dump();
  }
  return queue_command(parsed.value(), client_fd);
}

// The deadline is checked here (a command that arrives late is not even queued) and again by the loop.
std::string ControlServer::queue_command(const ControlRequest& request, int client_fd) {
  ControlCommand command = request.command;
  const std::uint64_t now = monotonic_ns();
  if (command.deadline_ns == 0) command.deadline_ns = now + options_.default_deadline_ns;
  const nlohmann::json at_cycle = command.has_at_cycle ? nlohmann::json(command.at_cycle) : nlohmann::json();
  auto server_rejects = [&](RejectReason reason) {
    // Decided by the server, the loop never saw it: no seq, no cycle; the request's id and at_cycle say which
    // it was.
    return server_rejection(command.kind, {0, 0, OutcomeKind::kRejected, reason}, request.id, at_cycle)
        .dump();
  };
  if (now > command.deadline_ns) return server_rejects(RejectReason::kDeadlinePassed);
  const bool waits = from_loop_ != nullptr && command.kind != CommandKind::kShutdown;
  // A pause or a shutdown is never turned away for what others left waiting (docs/design.md §14): the other
  // commands may use neither the last kReservedQueueSlots of the loop's queue nor more than
  // kMaxWaitingReplies waiting replies; a pause is bounded per connection instead (and connections are
  // bounded per user).
  const bool reserved = command.kind == CommandKind::kShutdown || command.kind == CommandKind::kPause;
  if (waits && !reserved && waiting_.size() >= kMaxWaitingReplies)
    return server_rejects(RejectReason::kTooManyWaiting);
  if (command.kind == CommandKind::kPause && waiting_pauses(client_fd) >= kMaxWaitingPausesPerConnection)
    return server_rejects(RejectReason::kTooManyWaiting);
  command.seq = seq_.load(std::memory_order_relaxed) + 1;
  const bool room = reserved || to_loop_.size() < kCommandQueueCapacity - kReservedQueueSlots;
  if (!room || !to_loop_.try_push(command)) {
    return error_response("command queue is full (the loop is not taking commands); not applied, try again");
  }
  seq_.store(command.seq, std::memory_order_relaxed);
  if (waits) {
    waiting_.push_back({command.seq, client_fd, command.kind, request.id, at_cycle});
    return {};
  }
  if (command.kind == CommandKind::kShutdown && on_shutdown_) on_shutdown_();
  // Shutdown: the daemon's main thread stops the loop (and the drive) whatever the loop's state; unit tests
  // without an outcome queue only learn that the loop has it.
  nlohmann::json j{{"ok", true},
                   {"cmd", std::string(to_string(command.kind))},
                   {"seq", command.seq},
                   {"outcome", command.kind == CommandKind::kShutdown ? "accepted" : "queued"}};
  if (!request.id.is_null()) j["id"] = request.id;
  return j.dump();
}

void ControlServer::deliver_outcomes(const ReplySink& sink) {
  if (from_loop_ == nullptr) return;
  CommandOutcome outcome;
  while (from_loop_->try_pop(outcome)) {
    const auto it = std::find_if(waiting_.begin(), waiting_.end(),
                                 [&](const WaitingReply& w) { return w.seq == outcome.seq; });
    if (it == waiting_.end())
      continue;  // its client left; the outcome is in the log of the ring (command_ack)
    if (it->client_fd >= 0) sink(it->client_fd, outcome_response(it->kind, outcome, it->id).dump());
    if (outcome.kind != OutcomeKind::kScheduled)
      waiting_.erase(it);  // the final outcome follows at its cycle
  }
}

// After the loop has ended nothing can apply a queued command any more: say so, rather than close silently.
void ControlServer::answer_waiting_on_stop(const ReplySink& sink) {
  deliver_outcomes(sink);
  for (const WaitingReply& w : waiting_) {
    const CommandOutcome stopped{w.seq, 0, OutcomeKind::kRejected, RejectReason::kStopping};
    if (w.client_fd >= 0) sink(w.client_fd, server_rejection(w.kind, stopped, w.id, w.at_cycle).dump());
  }
  waiting_.clear();
}

bool ControlServer::has_waiting(int client_fd) const {
  return std::any_of(waiting_.begin(), waiting_.end(),
                     [&](const WaitingReply& w) { return w.client_fd == client_fd; });
}

std::size_t ControlServer::waiting_pauses(int client_fd) const {
  return static_cast<std::size_t>(std::count_if(waiting_.begin(), waiting_.end(), [&](const WaitingReply& w) {
    return w.client_fd == client_fd && w.kind == CommandKind::kPause;
  }));
}

void ControlServer::forget_client(int client_fd) {
  std::erase_if(waiting_, [&](const WaitingReply& w) { return w.client_fd == client_fd; });
}

void ControlServer::run() {
  pthread_setname_np(pthread_self(), "bikesim-ctl");
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  const ReplySink to_client = [&clients](int fd, std::string reply) {
    for (auto& c : clients) {
      if (c.fd == fd) c.out += reply + "\n";
    }
  };
  for (;;) {
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    // During an accept back-off the listening socket is left out (a negative fd is ignored by poll()).
    fds.push_back({conn_->accepting(Clock::now()) ? listen_fd_ : -1, POLLIN, 0});
    std::optional<Clock::time_point> next_idle;
    for (const auto& c : clients) {
      fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
      if (has_waiting(c.fd)) continue;  // not idle (close_idle): its deadline must not make poll() spin
      if (!next_idle || c.slot.deadline < *next_idle) next_idle = c.slot.deadline;
    }
    // The connection policy's timeout (idle deadlines, accept back-off), and at most 2 ms while replies wait
    // for the loop's outcomes (the loop never signals: it must not block).
    int timeout_ms = conn_->poll_timeout_ms(next_idle, Clock::now());
    if (!waiting_.empty() && (timeout_ms < 0 || timeout_ms > 2)) timeout_ms = 2;
    if (poll(fds.data(), fds.size(), timeout_ms) < 0) {
      if (errno == EINTR) continue;
      spdlog::error("control socket: poll failed: {}", std::strerror(errno));
      break;
    }
    conn_->counters.poll_wakeups.fetch_add(1, std::memory_order_relaxed);
    if (fds[0].revents != 0) break;  // stop()
    deliver_outcomes(to_client);
    // Clients first (indices shifted by the two fixed entries), then new connections: a hang-up seen in this
    // wake-up frees its slot before a newcomer is given one, so that no idle client is evicted for a slot
    // that was already free (a client that closes and reconnects at once would otherwise displace one).
    for (std::size_t i = 0; i + 2 < fds.size(); ++i) {
      if (serve_client(clients[i], fds[i + 2].revents)) close_client(clients[i], "");
    }
    std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
    if (fds[1].revents & POLLIN) accept_new(clients);  // clients it evicts get fd -1
    close_idle(clients);
    std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
    conn_->report_logs(Clock::now(), false);
  }
  answer_waiting_on_stop(to_client);
  for (auto& c : clients) {
    if (!c.out.empty()) {
      [[maybe_unused]] const auto n = send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    }
    close_client(c, "");
  }
  conn_->report_logs(Clock::now(), true);  // the suppressed counts are not lost at shutdown
}

// Returns true when the client must be closed.
bool ControlServer::serve_client(Client& c, short rev) {
  char buffer[4096];
  bool close_it = (rev & (POLLERR | POLLNVAL)) != 0;
  if (!close_it && (rev & (POLLIN | POLLHUP))) {
    const ssize_t n = recv(c.fd, buffer, sizeof(buffer), 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      close_it = true;
    } else if (n > 0) {
      for (ssize_t b = 0; b < n; ++b) {
        const char ch = buffer[b];
        if (ch == '\n') {
          if (!c.discarding) {
            if (std::string reply = answer(c, c.in); !reply.empty()) c.out += reply + "\n";
          }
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
  return close_it;
}

// One complete request line of this client: a probation connection may only stop or read
// (connection_policy.hpp).
std::string ControlServer::answer(Client& c, std::string_view line) {
  conn_->policy.on_request(c.slot, Clock::now());
  if (c.slot.kind == detail::SlotKind::kProbation) {
    auto parsed = parse_control_request(line, options_.limits);
    if (parsed && !detail::ConnectionPolicy::allowed_on_probation(parsed->is_status, parsed->command.kind)) {
      conn_->counters.probation_rejected.fetch_add(1, std::memory_order_relaxed);
      const auto& l = conn_->policy.limits();
      return error_response(
          "the control socket is full (" + std::to_string(l.max_clients) + " connections, " +
          std::to_string(l.max_per_uid) +
          " per user): this connection may only send shutdown, pause or status; nothing was done");
    }
  }
  return handle_line(line, c.fd);
}

void ControlServer::accept_new(std::vector<Client>& clients) {
  // Bounded per wake-up, so that a flood of connections cannot starve the clients already served.
  for (int i = 0; i < kMaxAcceptsPerWake; ++i) {
    const detail::AcceptResult r = detail::accept_client(listen_fd_, conn_->spare);
    const auto now = Clock::now();
    switch (r.status) {
      case detail::AcceptStatus::kEmpty: return;
      case detail::AcceptStatus::kRetry: continue;
      case detail::AcceptStatus::kRefusedNoFds:
        conn_->counters.refused_no_fds.fetch_add(1, std::memory_order_relaxed);
        conn_->log_no_fds.log(now, [&] {
          return fmt::format("control: out of file descriptors ({}): a waiting client was told so and closed",
                             std::strerror(r.error));
        });
        continue;
      case detail::AcceptStatus::kStuck:
        conn_->counters.accept_stalls.fetch_add(1, std::memory_order_relaxed);
        conn_->accept_paused_until = now + detail::kAcceptBackoff;
        conn_->spare.acquire();  // if an earlier refusal could not take it back
        conn_->log_stalled.log(now, [&] {
          return fmt::format("control: cannot accept a connection ({}); accepting again in {} ms",
                             std::strerror(r.error), detail::kAcceptBackoff.count());
        });
        return;
      case detail::AcceptStatus::kClient: break;
    }
    connections_.fetch_add(1, std::memory_order_relaxed);
    Client c;
    c.fd = r.fd;
    ucred cred{};
    socklen_t len = sizeof(cred);
    if (getsockopt(c.fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
      c.peer = {cred.pid, cred.uid, cred.gid};
      peer_pid_.store(cred.pid, std::memory_order_relaxed);
      peer_uid_.store(cred.uid, std::memory_order_relaxed);
      peer_gid_.store(cred.gid, std::memory_order_relaxed);
    }
    if (admit(c, clients)) clients.push_back(std::move(c));
  }
}

// Gives `c` a slot (connection_policy.hpp), closing the probation connection it displaces. False: `c` was
// refused.
bool ControlServer::admit(Client& c, std::vector<Client>& clients) {
  const auto now = Clock::now();
  const detail::Admission a = conn_->policy.admit(c.peer.uid, now);
  c.slot = a.slot;
  if (a.evict_id && *a.evict_id == c.slot.id) {  // no probation slots configured
    close_client(
        c, error_response("too many control connections (limit " + std::to_string(options_.max_clients) +
                          ", " + std::to_string(options_.max_clients_per_uid) + " per user)"));
    return false;
  }
  if (a.evict_id) {
    for (auto& other : clients) {
      if (other.fd < 0 || other.slot.id != *a.evict_id) continue;
      conn_->counters.evicted.fetch_add(1, std::memory_order_relaxed);
      conn_->log_evicted.log(now, [&] {
        return fmt::format(
            "control: closed the probation connection of pid {} uid {} for a newer one (pid {})",
            other.peer.pid, other.peer.uid, c.peer.pid);
      });
      close_client(other,
                   error_response("closed: the control socket is full and a newer connection took this "
                                  "spare slot"));
    }
  }
  if (c.slot.kind == detail::SlotKind::kProbation) {
    conn_->counters.probation_admitted.fetch_add(1, std::memory_order_relaxed);
    conn_->log_probation.log(now, [&] {
      return fmt::format(
          "control: connections full ({} in all, {} of uid {}): pid {} admitted on probation "
          "(shutdown, pause, status only)",
          conn_->policy.regular(),
          conn_->policy.regular_per_uid().count(c.peer.uid) != 0
              ? conn_->policy.regular_per_uid().at(c.peer.uid)
              : 0,
          c.peer.uid, c.peer.pid);
    });
  }
  spdlog::debug("control: client connected (pid {}, uid {}, gid {}{})", c.peer.pid, c.peer.uid, c.peer.gid,
                c.slot.kind == detail::SlotKind::kProbation ? ", on probation" : "");
  return true;
}

void ControlServer::close_idle(std::vector<Client>& clients) {
  const auto now = Clock::now();
  for (auto& c : clients) {
    if (c.fd < 0 || !detail::ConnectionPolicy::is_idle(c.slot, now)) continue;
    if (has_waiting(c.fd)) continue;  // waiting for the loop's decision (a scheduled command) is not idle
    conn_->counters.idle_closed.fetch_add(1, std::memory_order_relaxed);
    conn_->log_idle.log(now, [&] {
      return fmt::format("control: closed the idle connection of pid {} uid {}", c.peer.pid, c.peer.uid);
    });
    close_client(
        c, error_response(fmt::format("closed: no complete request line within {} s (idle connections are "
                                      "closed so that they cannot hold the slots)",
                                      options_.idle_timeout_s)));
  }
}

// Sends `farewell` (one response object, if not empty) without blocking, closes the socket, frees its slot.
void ControlServer::close_client(Client& c, std::string_view farewell) {
  if (c.fd < 0) return;
  if (!farewell.empty()) {
    const std::string line = std::string(farewell) + "\n";
    [[maybe_unused]] const auto n = send(c.fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  }
  forget_client(c.fd);
  close(c.fd);
  c.fd = -1;
  conn_->policy.release(c.slot);
}

}  // namespace bikesim::ipc
