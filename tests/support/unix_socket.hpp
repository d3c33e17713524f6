#pragma once
// A test's client end of a Unix stream socket (the control socket of a ControlServer or of a real bikesimd):
// connect, and one request line -> one answer line. Blocking; tests only.
#include <doctest/doctest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <string>

namespace bikesim::test {

// A connected, blocking stream socket to `path`; -1 if connect() failed.
inline int connect_unix(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  path.copy(addr.sun_path, sizeof(addr.sun_path) - 1);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends `line` and a '\n', and returns what comes back up to the next '\n' (or to EOF or the socket's receive
// timeout).
inline std::string request_line(int fd, const std::string& line) {
  const std::string out = line + "\n";
  REQUIRE(::send(fd, out.data(), out.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(out.size()));
  std::string answer;
  char c = 0;
  while (::recv(fd, &c, 1, 0) == 1 && c != '\n') answer += c;
  return answer;
}

}  // namespace bikesim::test
