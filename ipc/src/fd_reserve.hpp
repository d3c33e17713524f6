#pragma once
// Accepting control connections when the process is out of file descriptors (docs/design.md §8).
//
// accept4() failing with EMFILE leaves the connection in the backlog, so the listening socket stays readable
// and poll() returns at once, forever: a busy loop, and the client never hears anything. The classic way out
// (libev, nginx) is one descriptor held in reserve: on EMFILE close it, accept the waiting client into it,
// send that client a one-line error, close it, and take the reserve again. When even that fails (ENFILE: the
// system's table is full, or another thread took the freed number), the caller stops polling the listening
// socket for a short while.
#include <sys/types.h>

#include <cstdint>
#include <string>

namespace bikesim::ipc::detail {

// One descriptor (/dev/null, read-only) held so that it can be given up when descriptors run out.
class SpareFd {
 public:
  SpareFd() = default;
  ~SpareFd() { release(); }
  SpareFd(const SpareFd&) = delete;
  SpareFd& operator=(const SpareFd&) = delete;

  bool acquire();  // true if held afterwards
  void release();
  [[nodiscard]] bool held() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

enum class AcceptStatus {
  kClient,        // fd is a new client
  kEmpty,         // no connection is waiting (EAGAIN)
  kRetry,         // the connection went away before it was accepted (ECONNABORTED, EINTR): try the next one
  kRefusedNoFds,  // out of descriptors: the client was accepted on the spare, told so, and closed
  kStuck,         // out of descriptors (or memory) and nobody could be told: back off before accepting again
};

struct AcceptResult {
  AcceptStatus status = AcceptStatus::kEmpty;
  int fd = -1;
  int error = 0;  // errno of the failed accept4 (kRefusedNoFds, kStuck)
};

// accept4(SOCK_NONBLOCK | SOCK_CLOEXEC) with the spare-descriptor fallback described above.
[[nodiscard]] AcceptResult accept_client(int listen_fd, SpareFd& spare);

// The one-line reply (with '\n') for a client refused because descriptors ran out (`error`: EMFILE or
// ENFILE).
[[nodiscard]] std::string out_of_fds_reply(int error);

}  // namespace bikesim::ipc::detail
