// bikesimctl: watch and control a running bikesimd (docs/design.md §7, §8, §10).
// It reads the daemon's state ring (read-only shared memory) and talks to its control socket. The command
// line is parsed in command_line.cpp; this file has main() and the helpers the commands share.
#include <signal.h>

#include <chrono>
#include <csignal>
#include <cstdio>

#include "bikesim/config/config_error.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

std::atomic<bool> g_interrupted{false};

namespace {
void on_interrupt(int) { g_interrupted.store(true); }
}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

ipc::RingReaderOptions default_reader_options(const CtlContext& ctx) {
  ipc::RingReaderOptions o;
  o.max_heartbeat_age = std::chrono::nanoseconds(static_cast<std::int64_t>(ctx.max_heartbeat_age_s * 1e9));
  return o;
}

std::optional<ipc::StateRingReader> attach_or_explain(CtlContext& ctx,
                                                      const ipc::RingReaderOptions& options) {
  auto r = ipc::StateRingReader::attach(ctx.ring_path, options);
  if (r.ok()) return std::move(r.value());
  const auto code = r.error().code;
  const bool not_running =
      code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kStale || code == ipc::ErrorCode::kNotReady;
  std::fprintf(stderr, "bikesimctl: %s%s\n", not_running ? "bikesimd is not running: " : "",
               r.error().message.c_str());
  if (code == ipc::ErrorCode::kMissing) {
    std::fprintf(
        stderr,
        "  (looked for the state ring at %s; use --ring PATH, BIKESIM_RING or --config FILE to change)\n",
        ctx.ring_path.c_str());
  }
  ctx.exit_code = not_running ? kExitNotRunning : kExitError;
  return std::nullopt;
}

}  // namespace bikesim::ctl

int main(int argc, char** argv) {
  try {
    return bikesim::ctl::run(argc, argv);
  } catch (const bikesim::config::ConfigError& e) {
    std::fprintf(stderr, "bikesimctl: bad configuration (--config): %s\n", e.what());
    return 78;
  }
}
