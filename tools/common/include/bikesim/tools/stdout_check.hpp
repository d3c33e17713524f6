#pragma once
// The end of a command-line tool's main(): stdout is flushed and checked, so that output that could not be
// written (a full disk, /dev/full, a closed pipe) is an error with a message, not a silent exit 0.
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace bikesim::tools {

// Returns `exit_code`, or 1 (if it was 0) after a message on stderr when writing stdout failed.
[[nodiscard]] inline int finish_stdout(const char* tool, int exit_code) {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout)) return exit_code;
  const int e = errno;
  std::fprintf(stderr, "%s: cannot write the output to stdout: %s\n", tool,
               e != 0 ? std::strerror(e) : "write error");
  return exit_code == 0 ? 1 : exit_code;
}

}  // namespace bikesim::tools
