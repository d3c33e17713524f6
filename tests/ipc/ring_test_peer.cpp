// ring_test_peer: the other process of the ipc tests (and a tiny stand-in writer for tool tests without
// bikesimd).
//   read PATH [--from-oldest]            reader: checks every sample, prints "result accepted=.. lost=.. ..."
//   write PATH RATE_HZ SECONDS [SLOTS]   writer of self-checking samples (RATE_HZ 0 = full speed)
//   hold PATH                            creates a ring and keeps it alive until killed
//   die PATH                             creates a ring and exits without cleaning up (a crashed daemon)
//   fake-daemon RING SOCKET SECONDS      1 kHz loop + control server: applies commands, acks them in the ring
#include <signal.h>
#include <spdlog/spdlog.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bikesim/core/run_state.hpp"
#include "bikesim/ipc/control_server.hpp"
#include "bikesim/ipc/ring_status.hpp"
#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "ring_test_support.hpp"

using namespace bikesim;
using namespace bikesim::ipc;

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::uint64_t now_ns(clockid_t c) {
  timespec ts{};
  clock_gettime(c, &ts);
  return std::uint64_t(ts.tv_sec) * 1'000'000'000ull + std::uint64_t(ts.tv_nsec);
}

RingWriterOptions slots(std::size_t n) {
  RingWriterOptions o;
  o.slot_count = n;
  return o;
}

int fail(const std::string& message) {
  std::printf("error: %s\n", message.c_str());
  std::fflush(stdout);
  return 2;
}

int run_read(const std::string& path, bool from_oldest) {
  RingReaderOptions opt;
  opt.wait_for_writer = std::chrono::seconds(5);
  opt.max_heartbeat_age = std::chrono::seconds(30);
  opt.from_oldest = from_oldest;
  auto r = StateRingReader::attach(path, opt);
  if (!r) return fail(r.error().message);
  StateRingReader& reader = r.value();
  const std::uint64_t start = reader.cursor();
  std::uint64_t bad = 0, misplaced = 0, laps = 0;
  std::printf("ready start=%llu\n", static_cast<unsigned long long>(start));
  std::fflush(stdout);
  core::CycleRecord rec;
  std::uint64_t empties = 0;
  bool writer_gone = false;
  for (;;) {
    const ReadResult res = reader.read_next(rec);
    if (res.status == ReadStatus::kOk) {
      if (!ipc::test::record_is_intact(rec)) ++bad;
      if (rec.cycle != reader.cursor() - 1) ++misplaced;
    } else if (res.status == ReadStatus::kLapped) {
      ++laps;
    } else if (res.status == ReadStatus::kEmpty) {
      if (writer_gone) break;  // drained after the writer left
      if (++empties % 256 == 0) {
        writer_gone = reader.check() != WriterLiveness::kAlive;
        if (!writer_gone) std::this_thread::yield();
      }
    }
  }
  std::printf(
      "result accepted=%llu lost=%llu torn=%llu bad=%llu misplaced=%llu start=%llu end=%llu laps=%llu\n",
      static_cast<unsigned long long>(reader.accepted()), static_cast<unsigned long long>(reader.lost()),
      static_cast<unsigned long long>(reader.torn()), static_cast<unsigned long long>(bad),
      static_cast<unsigned long long>(misplaced), static_cast<unsigned long long>(start),
      static_cast<unsigned long long>(reader.cursor()), static_cast<unsigned long long>(laps));
  std::fflush(stdout);
  return 0;
}

int run_write(const std::string& path, double rate_hz, double seconds, std::size_t slots) {
  RingWriterOptions opt;
  opt.slot_count = slots;
  opt.period_ns = rate_hz > 0 ? static_cast<std::uint64_t>(1e9 / rate_hz) : 0;
  auto w = StateRingWriter::create(path, opt);
  if (!w) return fail(w.error().message);
  StateRingWriter& writer = w.value();
  std::printf("ready\n");
  std::fflush(stdout);
  const std::uint64_t t0 = now_ns(CLOCK_MONOTONIC);
  const auto end = t0 + static_cast<std::uint64_t>(seconds * 1e9);
  std::uint64_t k = 0;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (!g_stop) {
    writer.publish(ipc::test::make_checked_record(k++));
    if ((k & 1023) == 0 || rate_hz > 0) {
      writer.heartbeat_now();
      if (now_ns(CLOCK_MONOTONIC) >= end) break;
    }
    if (rate_hz > 0) {
      next.tv_nsec += static_cast<long>(1e9 / rate_hz);
      while (next.tv_nsec >= 1'000'000'000) {
        next.tv_nsec -= 1'000'000'000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
  }
  std::printf("written=%llu\n", static_cast<unsigned long long>(writer.published()));
  std::fflush(stdout);
  return 0;
}

int run_hold(const std::string& path, bool die) {
  auto w = StateRingWriter::create(path, slots(64));
  if (!w) return fail(w.error().message);
  std::printf("ready pid=%d generation=%llu\n", getpid(), static_cast<unsigned long long>(w->generation()));
  std::fflush(stdout);
  if (die) _exit(0);  // no destructor: the file stays, as after a crash
  while (!g_stop) {
    w->heartbeat_now();
    usleep(10'000);
  }
  return 0;
}

// A stand-in for bikesimd's loop: enough to exercise bikesimctl end to end without the daemon.
int run_fake_daemon(const std::string& ring_path, const std::string& socket_path, double seconds) {
  auto w = StateRingWriter::create(ring_path, slots(4096));
  if (!w) return fail(w.error().message);
  StateRingWriter& writer = w.value();
  auto status_reader = StateRingReader::attach(ring_path, {});
  if (!status_reader) return fail(status_reader.error().message);
  CommandQueue queue;
  OutcomeQueue outcomes;
  std::atomic<bool> shutdown{false};
  ControlServerOptions sopt;
  sopt.socket_path = socket_path;
  ControlServer server(
      sopt, queue, [&] { return ring_status_json(status_reader.value()); }, [&] { shutdown = true; },
      &outcomes);
  if (auto r = server.start(); !r) return fail(r.error().message);
  std::printf("ready\n");
  std::fflush(stdout);

  core::LoopCounters counters;
  counters.start_realtime_ns = now_ns(CLOCK_REALTIME);
  core::CycleRecord rec;
  auto state = core::RunState::kRunning;
  double speed = 5.0, perturb_left_s = 0.0, perturb_Nm = 0.0;
  std::uint64_t ack = 0;
  const std::uint64_t period = 1'000'000;
  std::uint64_t deadline = now_ns(CLOCK_MONOTONIC) + period;
  const std::uint64_t cycles = static_cast<std::uint64_t>(seconds * 1000.0);
  for (std::uint64_t k = 0; k < cycles && !shutdown && !g_stop; ++k) {
    timespec ts{static_cast<time_t>(deadline / 1'000'000'000ull),
                static_cast<long>(deadline % 1'000'000'000ull)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const std::uint64_t woke = now_ns(CLOCK_MONOTONIC);
    const std::uint64_t latency = woke > deadline ? woke - deadline : 0;
    deadline += period;
    ControlCommand c;
    while (queue.try_pop(c)) {
      // As the real loop: past its deadline a command is dropped, else it is applied at once (no state table
      // here).
      if (c.deadline_ns != 0 && woke > c.deadline_ns) {
        outcomes.try_push({c.seq, k, OutcomeKind::kRejected, RejectReason::kDeadlinePassed});
        continue;
      }
      outcomes.try_push({c.seq, k, OutcomeKind::kApplied, RejectReason::kNone});
      switch (c.kind) {
        case CommandKind::kSetSpeed: speed = c.speed_mps; break;
        case CommandKind::kPause: state = core::RunState::kPaused; break;
        case CommandKind::kResume: state = core::RunState::kRunning; break;
        case CommandKind::kPerturb:
          if (c.perturb_axis == PerturbAxis::kRoll) {
            perturb_Nm = c.amplitude_Nm;
            perturb_left_s = c.duration_s;
          }
          break;
        case CommandKind::kShutdown: shutdown = true; break;
        default: break;
      }
      ack = c.seq;
    }
    rec.t_s = static_cast<double>(k) * 1e-3;
    rec.cycle = k;
    rec.v_mps = speed;
    rec.phi_rad = 0.01 * std::sin(rec.t_s);
    rec.delta_rad = 0.02 * std::cos(rec.t_s);
    rec.T_phi_Nm = perturb_left_s > 0 ? perturb_Nm : 0.0;
    perturb_left_s -= 1e-3;
    rec.state = static_cast<std::uint64_t>(state);
    rec.wake_latency_us = static_cast<double>(latency) * 1e-3;
    rec.command_ack = ack;
    rec.stamp_ns = now_ns(CLOCK_REALTIME);
    counters.cycles = k + 1;
    counters.max_latency_ns = std::max(counters.max_latency_ns, latency);
    counters.latency_histogram_us[std::min<std::uint64_t>(latency / 1000, core::kLatencyHistogramBins - 1)]++;
    writer.publish(rec);
    writer.update_counters(counters);
    writer.heartbeat(woke, rec.stamp_ns);
  }
  writer.update_counters_full(counters);
  server.stop();
  std::printf("done cycles=%llu\n", static_cast<unsigned long long>(counters.cycles));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  spdlog::set_level(spdlog::level::warn);
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "read" && argc >= 3)
    return run_read(argv[2], argc >= 4 && std::string(argv[3]) == "--from-oldest");
  if (mode == "write" && argc >= 5) {
    return run_write(argv[2], std::atof(argv[3]), std::atof(argv[4]),
                     argc >= 6 ? static_cast<std::size_t>(std::atoll(argv[5])) : 16384);
  }
  if (mode == "hold" && argc >= 3) return run_hold(argv[2], false);
  if (mode == "die" && argc >= 3) return run_hold(argv[2], true);
  if (mode == "fake-daemon" && argc >= 5) return run_fake_daemon(argv[2], argv[3], std::atof(argv[4]));
  std::fprintf(
      stderr,
      "usage: ring_test_peer read PATH [--from-oldest] | write PATH RATE_HZ SECONDS [SLOTS] | hold PATH | "
      "die PATH | fake-daemon RING SOCKET SECONDS\n");
  return 64;
}
