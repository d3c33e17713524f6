#pragma once
// The control socket server (docs/design.md §8): a non-RT thread with poll(), a Unix stream socket, several
// clients, one JSON request per line. Validated commands go to the RT loop through the SPSC queue; `status`
// is answered from the daemon's StatusProvider; `shutdown` is also queued and additionally calls the shutdown
// callback (to wake the daemon's main thread). A command's reply waits for the loop's outcome (the
// OutcomeQueue back from the loop, docs/design.md §14): applied / no change / rejected, never a guess. The
// server knows nothing else of the loop.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "bikesim/ipc/command_outcome.hpp"
#include "bikesim/ipc/control_command.hpp"
#include "bikesim/ipc/control_protocol.hpp"
#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

struct ControlServerOptions {
  std::string socket_path = "/run/bikesim/control.sock";
  ControlLimits limits;
  std::size_t max_line_bytes = kMaxControlLineBytes;
  // Connection limits (docs/design.md §8 "Connection limits"): regular connections in all and per user (uid
  // from SO_PEERCRED); beyond them up to `probation_slots` connections that may only send shutdown, pause or
  // status (a newer one closes the oldest); every connection without a complete request line for
  // `idle_timeout_s` is closed.
  std::size_t max_clients = 16;
  std::size_t max_clients_per_uid = 8;
  std::size_t probation_slots = 4;
  double idle_timeout_s = 5.0;
  std::string group = "bikesim";  // chgrp the socket to this group when it exists
  unsigned mode = 0660;
  // A command without "deadline_ns" must reach the loop within this time of its arrival, or it is dropped.
  std::uint64_t default_deadline_ns = 2'000'000'000;
};

// Commands other than pause whose reply waits for the loop (the loop's queue plus its schedule).
inline constexpr std::size_t kMaxWaitingReplies = kCommandQueueCapacity + kScheduleCapacity;
// The last slots of the loop's command queue, kept for pause and shutdown.
inline constexpr std::size_t kReservedQueueSlots = 8;
// Pauses of one connection waiting for the loop's decision (they are outside kMaxWaitingReplies).
inline constexpr std::size_t kMaxWaitingPausesPerConnection = 4;

// The most recent peer (SO_PEERCRED), for logs and tests.
struct PeerCredentials {
  std::int64_t pid = -1;
  std::int64_t uid = -1;
  std::int64_t gid = -1;
};

// What the server counted since it started (also in the status answer's "control" object).
struct ControlCounters {
  std::uint64_t poll_wakeups = 0;    // returns from poll(): bounded even when descriptors run out
  std::uint64_t refused_no_fds = 0;  // clients told "out of file descriptors" (accepted on the spare fd)
  std::uint64_t accept_stalls = 0;   // accept failures nobody could be told about (accepts paused briefly)
  std::uint64_t idle_closed = 0;     // connections closed for sending no complete request line in time
  std::uint64_t probation_admitted = 0;  // connections beyond the regular limits
  std::uint64_t evicted = 0;             // probation connections closed to make room for a newer one
  std::uint64_t probation_rejected = 0;  // requests refused on probation (not shutdown, pause or status)
};

namespace detail {
struct Client;
struct ConnectionState;
}  // namespace detail

class ControlServer {
 public:
  // Builds the status object (without "ok"); called on the server thread. E.g. ring_status_json(reader).
  using StatusProvider = std::function<nlohmann::json()>;
  // Called on the server thread after a shutdown command was queued.
  using ShutdownCallback = std::function<void()>;

  // `from_loop` null: no outcomes come back (unit tests); a command's reply then says "queued", not its
  // outcome.
  ControlServer(ControlServerOptions options, CommandQueue& to_loop, StatusProvider status,
                ShutdownCallback on_shutdown, OutcomeQueue* from_loop = nullptr);
  ~ControlServer();  // stop()
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Binds the socket (removing a stale socket file; refusing if another server answers on it or the path is
  // not a socket), sets its mode/group and starts the thread.
  [[nodiscard]] Result<void> start();
  // Stops the thread, closes every client, removes the socket file. Idempotent. Call it after the loop has
  // ended: the commands still waiting for an outcome are then answered "rejected: stopping" (they can no
  // longer apply).
  void stop();

  [[nodiscard]] bool running() const noexcept { return thread_.joinable(); }
  [[nodiscard]] std::uint64_t last_seq() const noexcept { return seq_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t connections_accepted() const noexcept {
    return connections_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] PeerCredentials last_peer() const noexcept;
  [[nodiscard]] ControlCounters counters() const noexcept;

  // One request line -> its response line (without '\n'), or "" when the reply waits for the loop's outcome
  // (then it comes from deliver_outcomes()). Runs on the server thread; call it directly only while the
  // server is not running (tests), because it is the queue's single producer.
  [[nodiscard]] std::string handle_line(std::string_view line, int client_fd = -1);

 private:
  // A command queued to the loop whose reply waits for its outcome.
  struct WaitingReply {
    std::uint64_t seq = 0;
    int client_fd = -1;
    CommandKind kind = CommandKind::kNone;
    nlohmann::json id;
    nlohmann::json at_cycle;  // the request's, null if none: echoed when the server itself rejects it
  };
  // Called with (client fd, reply line) for each decided command whose client is still connected.
  using ReplySink = std::function<void(int, std::string)>;

  void run();
  // Connection handling (accept, limits, idle timeout: connection_state.hpp). Server thread only.
  void accept_new(std::vector<detail::Client>& clients);
  [[nodiscard]] bool admit(detail::Client& c, std::vector<detail::Client>& clients);
  [[nodiscard]] bool serve_client(detail::Client& c, short revents);
  [[nodiscard]] std::string answer(detail::Client& c, std::string_view line);
  void close_idle(std::vector<detail::Client>& clients);
  void close_client(detail::Client& c, std::string_view farewell);
  std::string handle_line_unchecked(std::string_view line, int client_fd);
  std::string queue_command(const ControlRequest& request, int client_fd);
  void deliver_outcomes(const ReplySink& sink);
  void answer_waiting_on_stop(const ReplySink& sink);
  [[nodiscard]] std::size_t waiting_pauses(int client_fd) const;
  void forget_client(int client_fd);
  [[nodiscard]] bool has_waiting(int client_fd) const;

  ControlServerOptions options_;
  CommandQueue& to_loop_;
  OutcomeQueue* from_loop_;
  std::vector<WaitingReply> waiting_;  // server thread only
  StatusProvider status_;
  ShutdownCallback on_shutdown_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop() wakes poll()
  std::uint64_t inode_ = 0;
  std::thread thread_;
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> connections_{0};
  std::atomic<std::int64_t> peer_pid_{-1}, peer_uid_{-1}, peer_gid_{-1};
  std::unique_ptr<detail::ConnectionState> conn_;
};

}  // namespace bikesim::ipc
