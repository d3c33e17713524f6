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

// The end of a tool whose command changed state: its exit code is the command's outcome whatever stdout does,
// and a failure to print the reply is said on stderr with that outcome (`outcome`, e.g. "the command was
// applied (cycle 12, seq 3)"). An empty `outcome` (nothing was decided) is finish_stdout().
[[nodiscard]] inline int finish_stdout_after_command(const char* tool, int exit_code, const char* outcome) {
  if (outcome == nullptr || *outcome == '\0') return finish_stdout(tool, exit_code);
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout)) return exit_code;
  const int e = errno;
  std::fprintf(stderr, "%s: could not write the reply to stdout (%s); %s\n", tool,
               e != 0 ? std::strerror(e) : "write error", outcome);
  return exit_code;
}

}  // namespace bikesim::tools
