// SYNC -> TPDO round trip on a real (v)CAN interface against bikesim-rig, seen from user space: the time from
// just before CanRig::end_cycle() sends RPDO1 + SYNC until an observer socket has received all three TPDOs
// answering it. Baseline in the same run: the same observer receiving one frame sent by the master socket
// (kernel vcan delivery between two sockets, no emulator in the path). Inside the QEMU guest (TCG) the
// figures are only indicative.
//   bikesim-can-sync-roundtrip --can vcan0 [--config FILE] [--cycles N]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/clock.hpp"
#include "bikesim/can/socketcan_bus.hpp"
#include "bikesim/rig/can_config_file.hpp"

namespace {
void sleep_until(std::uint64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000ull), static_cast<long>(t_ns % 1'000'000'000ull)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}
void print(const char* name, std::vector<double>& us, long lost) {
  if (us.empty()) {
    std::printf("%-34s no samples, %ld lost\n", name, lost);
    return;
  }
  std::sort(us.begin(), us.end());
  auto q = [&](double p) { return us[static_cast<std::size_t>(p * static_cast<double>(us.size() - 1))]; };
  std::printf("%-34s n=%zu p50=%.1f us p90=%.1f us p99=%.1f us max=%.1f us lost=%ld\n", name, us.size(),
              q(0.5), q(0.9), q(0.99), us.back(), lost);
}
// Opens the master's socket and the observer's (receiving only the TPDOs and the baseline id); false once it
// has printed why not.
bool open_buses(bikesim::can::SocketCanBus& master, bikesim::can::SocketCanBus& observer,
                const std::string& iface, const bikesim::can::CanRigConfig& cfg) {
  using namespace bikesim;
  try {
    master.open(iface);
    observer.open(iface);
  } catch (const can::SocketCanSetupError& e) {
    std::fprintf(stderr, "open %s: %s\n", iface.c_str(), e.what());
    return false;
  }
  const std::uint32_t ids[] = {can::tpdo_cob(1, cfg.drive_node_id), can::tpdo_cob(2, cfg.drive_node_id),
                               can::tpdo_cob(1, cfg.sensor_node_id), 0x7E0};
  try {
    observer.set_filters(ids);
  } catch (const can::SocketCanSetupError& e) {
    std::fprintf(stderr, "filters: %s\n", e.what());
    return false;
  }
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace bikesim;
  CLI::App app{"SYNC -> TPDO round trip against bikesim-rig"};
  std::string iface = "vcan0", config_path;
  long cycles = 3000;
  app.add_option("--can", iface, "interface");
  app.add_option("--config", config_path, "TOML with [rig.can]");
  app.add_option("--cycles", cycles, "cycles per measurement");
  CLI11_PARSE(app, argc, argv);
  const auto loaded = rig::can_rig_config_for_tool(config_path, "bikesim-can-sync-roundtrip");
  if (!loaded) return 2;
  can::CanRigConfig cfg = *loaded;
  can::SocketCanBus master, observer;
  if (!open_buses(master, observer, iface, cfg)) return 3;
  can::MonotonicClock clock;
  can::CanRig rig(master, clock, cfg);
  if (!rig.start() || !rig.enable_blocking()) {
    std::fprintf(stderr, "rig: %s\n", rig.error().c_str());
    return 1;
  }
  const std::uint64_t period = std::uint64_t{cfg.cycle_period_us} * 1000;
  std::vector<double> rt, base;
  rt.reserve(static_cast<std::size_t>(cycles));
  base.reserve(static_cast<std::size_t>(cycles));
  long rt_lost = 0, base_lost = 0;
  can::CanFrame f;
  std::uint64_t next = clock.now_ns() + period;
  for (long k = 0; k < cycles; ++k) {
    sleep_until(next);
    next += period;
    rig.read();
    rig.command(0.0);
    while (observer.receive(f)) {
    }
    const std::uint64_t t0 = clock.now_ns();
    rig.end_cycle(period);
    int got = 0;
    std::uint64_t t1 = t0;
    while (got < 3 && (t1 = clock.now_ns()) - t0 < 5 * period) {
      if (observer.receive(f) && f.id != 0x7E0) ++got;
    }
    if (got == 3)
      rt.push_back(double(t1 - t0) / 1e3);
    else
      ++rt_lost;
  }
  rig.disable_blocking();
  for (long k = 0; k < cycles; ++k) {
    sleep_until(next);
    next += period;
    while (observer.receive(f)) {
    }
    can::CanFrame probe;
    probe.id = 0x7E0;
    probe.dlc = 1;
    const std::uint64_t t0 = clock.now_ns();
    master.send(probe);
    bool got = false;
    std::uint64_t t1 = t0;
    while (!got && (t1 = clock.now_ns()) - t0 < 5 * period) got = observer.receive(f) && f.id == 0x7E0;
    if (got)
      base.push_back(double(t1 - t0) / 1e3);
    else
      ++base_lost;
  }
  std::printf("interface %s, period %u us\n", iface.c_str(), cfg.cycle_period_us);
  print("SYNC -> 3 TPDOs (via bikesim-rig)", rt, rt_lost);
  print("baseline: one frame socket->socket", base, base_lost);
  return 0;
}
