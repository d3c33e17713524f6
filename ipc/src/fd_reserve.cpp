#include "fd_reserve.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include "bikesim/ipc/control_protocol.hpp"

namespace bikesim::ipc::detail {

bool SpareFd::acquire() {
  if (fd_ < 0) fd_ = open("/dev/null", O_RDONLY | O_CLOEXEC);
  return fd_ >= 0;
}

void SpareFd::release() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

std::string out_of_fds_reply(int error) {
  std::string why;
  if (error == ENFILE) {
    why = "the system's file table is full (ENFILE)";
  } else {
    rlimit limit{};
    why = "it has all the descriptors its limit allows (EMFILE";
    if (getrlimit(RLIMIT_NOFILE, &limit) == 0) why += ", RLIMIT_NOFILE " + std::to_string(limit.rlim_cur);
    why += ")";
  }
  return error_response("bikesimd is out of file descriptors: " + why +
                        "; connection closed, nothing was done; try again later") +
         "\n";
}

AcceptResult accept_client(int listen_fd, SpareFd& spare) {
  const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd >= 0) return {AcceptStatus::kClient, fd, 0};
  const int err = errno;
  if (err == EAGAIN || err == EWOULDBLOCK) return {AcceptStatus::kEmpty, -1, 0};
  if (err == ECONNABORTED || err == EINTR || err == EPROTO) return {AcceptStatus::kRetry, -1, err};
  if ((err != EMFILE && err != ENFILE) || !spare.held()) return {AcceptStatus::kStuck, -1, err};
  spare.release();
  const int victim = accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (victim < 0) {
    spare.acquire();  // may fail too; the caller backs off and retries later
    return {AcceptStatus::kStuck, -1, err};
  }
  const std::string reply = out_of_fds_reply(err);
  [[maybe_unused]] const auto n = send(victim, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  close(victim);
  spare.acquire();
  return {AcceptStatus::kRefusedNoFds, -1, err};
}

}  // namespace bikesim::ipc::detail
