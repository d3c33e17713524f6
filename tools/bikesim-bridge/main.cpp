// bikesim-bridge: the pose, status and cycle records of bikesimd for browsers and robotics viewers, over the
// Foxglove WebSocket protocol v1, plus the bikesim viewer's files over HTTP, on one port (default
// 127.0.0.1:8765). Read-only: nothing a client sends reaches the daemon.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "bridge_options.hpp"
#include "sources.hpp"
#include "ws_server.hpp"

namespace {

using namespace bikesim::bridge;

// SIGINT/SIGTERM are blocked in every thread and taken here, so that the server thread can be woken safely.
void wait_for_signals(std::atomic<bool>& stop, WsServer& server) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  int sig = 0;
  sigwait(&set, &sig);
  stop.store(true);
  server.wake();
}

int serve(const BridgeOptions& o, WsServer& server, Hub& hub) {
  std::atomic<bool> stop{false};
  std::unique_ptr<DdsSource> dds;
  if (o.source == "dds") dds = std::make_unique<DdsSource>(o.dds, hub);  // throws on a DDS set-up error
  std::thread signals([&] { wait_for_signals(stop, server); });
  std::thread ticker([&] {
    while (!stop.load()) {
      server.request_tick();
      server.wake();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  std::thread source([&] {
    if (dds) {
      dds->run(stop);
    } else {
      run_ring_source(o.ring, hub, stop);
    }
  });
  std::printf(
      "bikesim-bridge: viewer http://%s:%d/  Foxglove ws://%s:%d (foxglove.websocket.v1), source %s\n",
      o.server.address.c_str(), server.port(), o.server.address.c_str(), server.port(),
      o.source == "dds" ? "DDS" : ("ring " + o.ring.ring_path).c_str());
  std::fflush(stdout);
  server.run(stop);
  const bool by_signal = stop.exchange(true);
  if (!by_signal) pthread_kill(signals.native_handle(), SIGTERM);  // the server ended on its own: end sigwait
  signals.join();
  ticker.join();
  source.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);

  BridgeOptions options;
  const int parse_rc = parse_bridge_options(argc, argv, options);
  if (parse_rc >= 0) return parse_rc;
  Hub hub;
  try {
    WsServer server(options.server, hub);
    hub.set_wake([&server] { server.wake(); });
    return serve(options, server, hub);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesim-bridge: %s\n", e.what());
    return 1;
  }
}
