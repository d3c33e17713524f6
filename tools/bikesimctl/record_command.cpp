// bikesimctl record FILE.csv: every cycle from the state ring into a CSV file, with exact loss accounting.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "bikesim/ipc/csv_record_writer.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

// Why a recording stops, and with which exit code.
struct RecordEnd {
  std::string reason = "stopped";
  int exit_code = kExitOk;
  bool draining = false;  // the writer is gone: read what is left, then stop
};

// The writer's state every 100 ms: a truncated ring, a restart or a stopped daemon ends the recording.
void check_writer(ipc::StateRingReader& reader, const CtlContext& ctx, RecordEnd& end) {
  const auto liveness = reader.check();
  if (liveness == ipc::WriterLiveness::kTruncated) {
    end = {"the state ring " + ctx.ring_path +
               " was truncated under the recording by another process; what was recorded is kept",
           kExitError, true};
  } else if (liveness == ipc::WriterLiveness::kRestarted) {
    // Another daemon run is a different experiment: do not splice it into this file.
    end = {"the daemon restarted (new generation at " + ctx.ring_path +
               "); stopping so runs are not mixed, start a new recording",
           kExitRestarted, true};
  } else if (liveness != ipc::WriterLiveness::kAlive) {
    end = {"the daemon stopped (" + std::string(ipc::to_string(liveness)) + ")", kExitOk, true};
  }
}

struct Written {
  std::uint64_t count = 0, first_cycle = 0, last_cycle = 0;
};

// Reads samples into the CSV until the target, Ctrl-C, the wall-clock end or the writer's end.
RecordEnd record_samples(ipc::StateRingReader& reader, ipc::CsvRecordWriter& csv, const CtlContext& ctx,
                         const RecordOptions& opt, std::uint64_t target, Written& w) {
  const auto wall_end = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<std::int64_t>(opt.duration_s * 1000.0));
  RecordEnd end;
  core::CycleRecord rec;
  auto last_check = std::chrono::steady_clock::now();
  for (;;) {
    if (target != 0 && w.count >= target) return {"duration reached"};
    if (g_interrupted) return {"interrupted"};
    const ipc::ReadResult res = reader.read_next(rec);
    if (res.status == ipc::ReadStatus::kOk) {
      if (w.count == 0) w.first_cycle = rec.cycle;
      w.last_cycle = rec.cycle;
      if (!csv.write(rec)) return end;  // reported by close()
      ++w.count;
      continue;
    }
    if (res.status != ipc::ReadStatus::kEmpty) continue;  // lapped / torn: counted by the reader
    if (end.draining) return end;
    const auto now = std::chrono::steady_clock::now();
    if (target == 0 && opt.duration_s > 0 && now >= wall_end) return {"duration reached"};
    if (now - last_check > std::chrono::milliseconds(100)) {
      last_check = now;
      check_writer(reader, ctx, end);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

}  // namespace

int run_record(CtlContext& ctx, const RecordOptions& opt) {
  ipc::RingReaderOptions ro = default_reader_options(ctx);
  ro.wait_for_writer = std::chrono::milliseconds(static_cast<std::int64_t>(opt.wait_s * 1000.0));
  ro.from_oldest = opt.from_oldest;
  // An existing recording is refused before anything else happens (and never touched).
  struct stat st {};
  if (!opt.force && opt.file != "-" && ::stat(opt.file.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    std::fprintf(
        stderr,
        "bikesimctl record: %s exists; recordings are never overwritten (use --force to replace it)\n",
        opt.file.c_str());
    return kExitUsage;
  }
  auto reader = attach_or_explain(ctx, ro);
  if (!reader) return ctx.exit_code;
  // --duration counts cycles (period from the ring header) so a recording has exactly duration / period rows.
  const std::uint64_t period_ns = reader->period_ns();
  std::uint64_t target = 0;
  if (opt.duration_s > 0 && period_ns > 0) {
    target = static_cast<std::uint64_t>(std::llround(opt.duration_s * 1e9 / static_cast<double>(period_ns)));
    if (target == 0) {  // it used to record until the ring was empty and say "Ctrl-C to stop"
      std::fprintf(
          stderr,
          "bikesimctl record: --duration %g is shorter than one cycle of the daemon (%g s); allowed: 0 "
          "(until Ctrl-C) or at least one cycle\n",
          opt.duration_s, static_cast<double>(period_ns) * 1e-9);
      return kExitUsage;
    }
  }

  ipc::CsvRecordWriter csv;
  if (auto r = csv.open(opt.file, ipc::CsvOpenOptions{opt.force}); !r) {
    std::fprintf(stderr, "bikesimctl record: %s\n", r.error().message.c_str());
    return r.error().code == ipc::ErrorCode::kExists ? kExitUsage : kExitError;
  }
  install_interrupt_handler();
  std::fprintf(stderr, "bikesimctl record: recording %s from %s (generation %llu)%s\n", opt.file.c_str(),
               ctx.ring_path.c_str(), static_cast<unsigned long long>(reader->generation()),
               target ? (" for " + std::to_string(target) + " cycles").c_str() : ", Ctrl-C to stop");
  Written w;
  const RecordEnd end = record_samples(*reader, csv, ctx, opt, target, w);
  auto closed = csv.close();
  std::fprintf(stderr, "bikesimctl record: %s\n", end.reason.c_str());
  std::FILE* summary = opt.file == "-" ? stderr : stdout;  // keep a CSV on stdout clean
  std::fprintf(summary, "wrote %llu samples (cycles %llu..%llu) to %s; lost %llu to laps\n",
               static_cast<unsigned long long>(w.count), static_cast<unsigned long long>(w.first_cycle),
               static_cast<unsigned long long>(w.last_cycle), opt.file.c_str(),
               static_cast<unsigned long long>(reader->lost()));
  if (!closed) {
    std::fprintf(stderr, "bikesimctl record: %s\n", closed.error().message.c_str());
    return kExitError;
  }
  if (reader->lost() > 0) {
    std::fprintf(
        stderr,
        "bikesimctl record: %llu samples were overwritten before they could be written (the recording "
        "has gaps): write to a faster disk or /dev/shm\n",
        static_cast<unsigned long long>(reader->lost()));
    return kExitSamplesLost;
  }
  return end.exit_code;
}

}  // namespace bikesim::ctl
