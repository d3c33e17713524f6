#pragma once
// Who may hold a control connection (docs/design.md §8 "Connection limits"): pure bookkeeping, no sockets, so
// that it can be tested alone. The server asks admit() for every accepted connection and release()s it when
// it closes.
//
// - Regular connections: at most `max_clients` in all and `max_per_uid` per user (uid from SO_PEERCRED), so
// that one
//   user (or one runaway script) cannot take every slot.
// - Beyond those limits a connection is admitted "on probation": it may only send the commands that stop or
// read
//   (shutdown, pause, status), and its deadline is not extended by requests. At most `probation_slots` exist;
//   a newer one closes the oldest probation connection of the user that holds the most of them. So a pile of
//   idle connections can delay an operator's shutdown by nothing: it takes the place of the oldest idle one.
// - Every connection is closed when it has sent no complete request line for `idle_timeout`.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "bikesim/ipc/control_command.hpp"

namespace bikesim::ipc::detail {

using Clock = std::chrono::steady_clock;

struct ConnectionLimits {
  std::size_t max_clients = 16;     // regular connections, all users together
  std::size_t max_per_uid = 8;      // regular connections of one user
  std::size_t probation_slots = 4;  // connections beyond those limits (stop/read commands only)
  Clock::duration idle_timeout = std::chrono::seconds(5);
};

enum class SlotKind { kRegular, kProbation };

// The policy's record of one connection (kept in the server's client entry).
struct Slot {
  SlotKind kind = SlotKind::kRegular;
  std::int64_t uid = -1;
  std::uint64_t id = 0;        // admission order: smaller = older
  Clock::time_point deadline;  // closed as idle unless a complete line arrives (regular) before it
};

struct Admission {
  Slot slot;
  std::optional<std::uint64_t> evict_id;  // close this probation connection first (the slots were all taken)
};

class ConnectionPolicy {
 public:
  explicit ConnectionPolicy(ConnectionLimits limits) : limits_(limits) {}

  [[nodiscard]] Admission admit(std::int64_t uid, Clock::time_point now);
  void release(const Slot& slot);
  // A complete request line arrived: a regular connection's idle deadline moves on, a probation one's does
  // not.
  void on_request(Slot& slot, Clock::time_point now) const;
  [[nodiscard]] static bool is_idle(const Slot& slot, Clock::time_point now) { return now >= slot.deadline; }
  // What a probation connection may send (the commands that stop the rig or only read).
  [[nodiscard]] static bool allowed_on_probation(bool is_status, CommandKind kind);

  [[nodiscard]] std::size_t regular() const noexcept { return regular_; }
  [[nodiscard]] std::size_t probation() const noexcept { return probation_.size(); }
  [[nodiscard]] const std::map<std::int64_t, std::size_t>& regular_per_uid() const noexcept {
    return per_uid_;
  }
  [[nodiscard]] const ConnectionLimits& limits() const noexcept { return limits_; }

 private:
  [[nodiscard]] std::uint64_t probation_victim() const;

  ConnectionLimits limits_;
  std::uint64_t next_id_ = 1;
  std::size_t regular_ = 0;
  std::map<std::int64_t, std::size_t> per_uid_;  // regular connections per uid (entries with 0 are erased)
  struct Probationer {
    std::uint64_t id;
    std::int64_t uid;
  };
  std::vector<Probationer> probation_;  // oldest first
};

}  // namespace bikesim::ipc::detail
