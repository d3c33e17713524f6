// bikesimctl status | watch | stats: read-only views of the state ring (newest sample + header counters).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "bikesim/core/loop_counters.hpp"
#include "bikesim/core/rig_health_names.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/ipc/control_protocol.hpp"
#include "bikesim/ipc/ring_status.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

using nlohmann::json;

std::string fault_text(const json& s) {
  const auto fault = s["fault_code"].get<std::uint64_t>();
  const auto health = s["rig_health"].get<std::uint64_t>();
  if (fault == 0 && health == 0) return "none";
  // The names of docs/codes.md (the same as in run.json, events.csv and dds-status).
  return fmt::format("{} (fault_code {}), rig health {} (0x{:x})",
                     core::to_string(static_cast<core::FaultCode>(fault)), fault,
                     core::rig_health_names(health), health);
}

std::string format_uptime(double s) {
  const auto total = static_cast<std::uint64_t>(s);
  return fmt::format("{}:{:02}:{:02}", total / 3600, (total / 60) % 60, total % 60);
}

// The human view of status_json() (also the body of `watch`).
std::string status_text(const json& s) {
  const json& loop = s["loop"];
  const json& lat = loop["latency_us"];
  std::string out;
  out += fmt::format("state        {}\n", s["state"].get<std::string>());
  out += fmt::format("speed        {:.2f} m/s\n", s["speed_mps"].get<double>());
  out += fmt::format("roll         {:+8.3f} deg   rate {:+9.3f} deg/s\n", s["roll_deg"].get<double>(),
                     s["roll_rate_degps"].get<double>());
  out += fmt::format("steer        {:+8.3f} deg   rate {:+9.3f} deg/s   measured {:+8.3f} deg\n",
                     s["steer_deg"].get<double>(), s["steer_rate_degps"].get<double>(),
                     s["steer_measured_deg"].get<double>());
  out += fmt::format("torque       T_delta {:+7.3f} Nm   sensor {:+7.3f} Nm\n", s["T_delta_Nm"].get<double>(),
                     s["T_sensor_Nm"].get<double>());
  out += fmt::format("fault        {}\n", fault_text(s));
  out += fmt::format("cycle        {}   (t = {:.3f} s)\n", s["cycle"].get<std::uint64_t>(),
                     s["t_s"].get<double>());
  out += fmt::format("loop         {} cycles, {} overruns ({} events), max compute {:.1f} us\n",
                     loop["cycles"].get<std::uint64_t>(), loop["overruns"].get<std::uint64_t>(),
                     loop["overrun_events"].get<std::uint64_t>(), loop["max_compute_us"].get<double>());
  out += fmt::format("wake-up      p50 {:.0f} us   p99 {:.0f} us   max {:.1f} us\n", lat["p50"].get<double>(),
                     lat["p99"].get<double>(), lat["max"].get<double>());
  out += fmt::format("uptime       {}\n", format_uptime(loop["uptime_s"].get<double>()));
  out +=
      fmt::format("daemon       pid {}, generation {}, heartbeat {:.1f} ms ago\n",
                  s["ring"]["writer_pid"].get<std::uint64_t>(), s["ring"]["generation"].get<std::uint64_t>(),
                  s["ring"]["heartbeat_age_ms"].get<double>());
  return out;
}

}  // namespace

int run_status(CtlContext& ctx) {
  auto reader = attach_or_explain(ctx, default_reader_options(ctx));
  if (!reader) return ctx.exit_code;
  const json s = ipc::ring_status_json(*reader);
  if (ctx.json) {
    std::printf("%s\n", s.dump(2).c_str());
  } else {
    std::printf("%s", status_text(s).c_str());
  }
  return kExitOk;
}

int run_watch(CtlContext& ctx, double rate_hz, long count) {
  auto reader = attach_or_explain(ctx, default_reader_options(ctx));
  if (!reader) return ctx.exit_code;
  install_interrupt_handler();
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  for (long i = 0; (count <= 0 || i < count) && !g_interrupted; ++i) {
    const auto liveness = reader->check();
    if (liveness != ipc::WriterLiveness::kAlive) {
      std::printf("\nbikesimctl: the daemon is gone (%s)\n", std::string(ipc::to_string(liveness)).c_str());
      return kExitNotRunning;
    }
    const json s = ipc::ring_status_json(*reader);
    if (ctx.json) {
      std::printf("%s\n", s.dump().c_str());
    } else {
      // ANSI: cursor home + clear screen, then one screen of status.
      std::printf("\x1b[H\x1b[2Jbikesimctl watch   (%s, Ctrl-C to stop)\n\n%s", ctx.ring_path.c_str(),
                  status_text(s).c_str());
    }
    std::fflush(stdout);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  return kExitOk;
}

int run_stats(CtlContext& ctx, bool all_bins) {
  auto reader = attach_or_explain(ctx, default_reader_options(ctx));
  if (!reader) return ctx.exit_code;
  const core::LoopCounters c = reader->counters();
  const std::uint64_t total = ipc::latency_sample_count(c);
  if (ctx.json) {
    json bins = json::array();
    for (std::size_t b = 0; b < core::kLatencyHistogramBins; ++b) {
      if (c.latency_histogram_us[b] != 0 || all_bins)
        bins.push_back({{"lo_us", b}, {"count", c.latency_histogram_us[b]}});
    }
    const json j{{"cycles", c.cycles},
                 {"overruns", c.overruns},
                 {"overrun_events", c.overrun_events},
                 {"samples", total},
                 {"p50_us", ipc::latency_percentile_us(c, 0.5)},
                 {"p99_us", ipc::latency_percentile_us(c, 0.99)},
                 {"p999_us", ipc::latency_percentile_us(c, 0.999)},
                 {"max_us", static_cast<double>(c.max_latency_ns) * 1e-3},
                 {"max_compute_us", static_cast<double>(c.max_compute_ns) * 1e-3},
                 {"bin_width_us", 1},
                 {"histogram", bins}};
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("wake-up latency of the 1 kHz loop (%llu samples, 1 us bins; last bin: >= %zu us)\n",
              static_cast<unsigned long long>(total), core::kLatencyHistogramBins - 1);
  std::printf("p50 %.0f us   p99 %.0f us   p99.9 %.0f us   max %.1f us   overruns %llu\n\n",
              ipc::latency_percentile_us(c, 0.5), ipc::latency_percentile_us(c, 0.99),
              ipc::latency_percentile_us(c, 0.999), static_cast<double>(c.max_latency_ns) * 1e-3,
              static_cast<unsigned long long>(c.overruns));
  if (total == 0) {
    std::printf("(no samples yet)\n");
    return kExitOk;
  }
  std::uint64_t peak = 0;
  for (auto n : c.latency_histogram_us) peak = std::max(peak, n);
  std::printf("%10s %12s %8s  \n", "us", "count", "%");
  for (std::size_t b = 0; b < core::kLatencyHistogramBins; ++b) {
    const std::uint64_t n = c.latency_histogram_us[b];
    if (n == 0 && !all_bins) continue;
    const int bar = static_cast<int>(40.0 * static_cast<double>(n) / static_cast<double>(peak));
    std::printf("%4zu..%-4zu %12llu %7.3f%%  %s\n", b, b + 1, static_cast<unsigned long long>(n),
                100.0 * static_cast<double>(n) / static_cast<double>(total),
                std::string(static_cast<std::size_t>(bar), '#').c_str());
  }
  return kExitOk;
}

}  // namespace bikesim::ctl
