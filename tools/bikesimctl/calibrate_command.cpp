// bikesimctl calibrate torque-zero | torque-sign: the steer torque sensor's zero and sign from the daemon's
// state ring (the math: core/torque_calibration.hpp). Prints the config lines to use, or with --write puts
// them in a drop-in file of the daemon's config (FILE.d/50-torque-*.toml), keeping the previous one as .prev.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "bikesim/config/config.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/core/torque_calibration.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/hal/rig.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

constexpr double kDeg = core::kRadPerDeg;

struct Samples {
  std::vector<double> torque_Nm, steer_rad;
  double dt_s = 0.001;
  bool drive_enabled_seen = false;
};

int refuse(const std::string& why) {
  std::fprintf(stderr, "bikesimctl calibrate: refused: %s; nothing changed\n", why.c_str());
  return kExitRejected;
}

// The states in which the handlebars are not moved by the model: calibrating while RUNNING would measure the
// rider and the virtual bicycle, not the sensor.
std::string state_problem(std::uint64_t state) {
  const auto s = static_cast<core::RunState>(state);
  if (s == core::RunState::kRunning)
    return "the daemon is RUNNING (a rider on the bars and the model moving them); `bikesimctl pause` first";
  return {};
}

// Collects `duration_s` of consecutive cycles; a state change into RUNNING aborts (empty result, message in
// `error`).
std::optional<Samples> collect(CtlContext& ctx, const CalibrateOptions& opt, std::string& error) {
  auto reader = attach_or_explain(ctx, default_reader_options(ctx));
  if (!reader) return std::nullopt;
  Samples s;
  s.dt_s = static_cast<double>(reader->period_ns()) * 1e-9;
  const auto target = static_cast<std::size_t>(std::llround(opt.duration_s / s.dt_s));
  reader->seek_to_newest();
  install_interrupt_handler();
  core::CycleRecord rec;
  auto last_check = std::chrono::steady_clock::now();
  while (s.torque_Nm.size() < target) {
    if (g_interrupted) {
      error = "interrupted";
      return std::nullopt;
    }
    if (reader->read_next(rec).status == ipc::ReadStatus::kOk) {
      if (auto p = state_problem(rec.state); !p.empty()) {
        error = p;
        return std::nullopt;
      }
      s.drive_enabled_seen |= (rec.rig_health & hal::kDriveNotEnabled) == 0;
      s.torque_Nm.push_back(rec.T_sensor_Nm);
      s.steer_rad.push_back(rec.delta_meas_rad);
      continue;
    }
    if (std::chrono::steady_clock::now() - last_check > std::chrono::milliseconds(200)) {
      last_check = std::chrono::steady_clock::now();
      if (reader->check() != ipc::WriterLiveness::kAlive) {
        error = "the daemon stopped during the calibration";
        return std::nullopt;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  if (reader->lost() > 0) {
    error = fmt::format("{} samples were lost (the ring lapped the reader)", reader->lost());
    return std::nullopt;
  }
  return s;
}

// Writes `text` as the drop-in `name` of the config, keeping an existing one as NAME.prev, and checks that
// the config still loads with it (else the previous state is restored).
int write_drop_in(const std::string& config_path, const std::string& name, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path dir = config::drop_in_dir(config_path);
  const fs::path file = dir / name, prev = dir / (name + ".prev"), tmp = dir / ("." + name + ".tmp");
  std::error_code ec;
  fs::create_directories(dir, ec);
  {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) {
      std::fprintf(stderr, "bikesimctl calibrate: cannot write %s; nothing changed\n", tmp.c_str());
      return kExitError;
    }
  }
  const bool had = fs::exists(file, ec);
  if (had) fs::copy_file(file, prev, fs::copy_options::overwrite_existing, ec);
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    std::fprintf(stderr, "bikesimctl calibrate: cannot write %s: %s; nothing changed\n", file.c_str(),
                 ec.message().c_str());
    return kExitError;
  }
  try {
    (void)config::load_config(config_path);
  } catch (const std::exception& e) {
    if (had)
      fs::copy_file(prev, file, fs::copy_options::overwrite_existing, ec);
    else
      fs::remove(file, ec);
    std::fprintf(stderr,
                 "bikesimctl calibrate: the config would not load with the new values (%s); restored, "
                 "nothing changed\n",
                 e.what());
    return kExitRejected;
  }
  std::printf("wrote %s%s; restart bikesimd to use it\n", file.c_str(),
              had ? (" (the previous one is " + prev.string() + ")").c_str() : "");
  return kExitOk;
}

int finish(const CalibrateOptions& opt, const std::string& name, const std::string& lines) {
  const std::string text = "# Written by bikesimctl calibrate (" + name + ").\n" + lines;
  if (!opt.write) {
    std::printf("config lines (for %s, or --write to put them into %s/):\n%s", opt.config.c_str(),
                config::drop_in_dir(opt.config).c_str(), lines.c_str());
    return kExitOk;
  }
  return write_drop_in(opt.config, "50-" + name + ".toml", text);
}

int run_torque_zero(CtlContext& ctx, const CalibrateOptions& opt, const config::Config& cfg) {
  std::string error;
  std::fprintf(stderr, "bikesimctl calibrate torque-zero: hands off the handlebars for %.1f s...\n",
               opt.duration_s);
  const auto s = collect(ctx, opt, error);
  if (!s) return error.empty() ? ctx.exit_code : refuse(error);
  const core::TorqueZeroEstimate z = core::estimate_torque_zero(s->torque_Nm, s->steer_rad);
  if (z.steer_range_rad > opt.max_steer_motion_deg * kDeg)
    return refuse(
        fmt::format("the handlebars moved by {:.2f} deg (allowed {:.2f}): hands off, and hold them still "
                    "(READY or PAUSED) or let them rest",
                    z.steer_range_rad / kDeg, opt.max_steer_motion_deg));
  std::printf("torque offset %.4f N m, spread (std) %.4f N m over %zu samples; the bars moved %.3f deg\n",
              z.mean_Nm, z.std_Nm, z.samples, z.steer_range_rad / kDeg);
  if (cfg.rig_backend == config::RigBackend::kCan) {
    const auto& c = cfg.can_rig;
    const long zero = c.steer_torque_zero_counts + std::lround(z.mean_Nm / c.steer_torque_Nm_per_count);
    return finish(opt, "torque-zero", fmt::format("[rig.can]\nsteer_torque_zero_counts = {}\n", zero));
  }
  // The virtual rig has no separate reader calibration: its simulated sensor's offset is corrected instead.
  const double offset = cfg.virtual_rig.torque_sensor.torque_offset_Nm - z.mean_Nm;
  return finish(opt, "torque-zero",
                fmt::format("[rig.virtual.torque_sensor]\ntorque_offset_Nm = {:.6f}\n", offset));
}

int run_torque_sign(CtlContext& ctx, const CalibrateOptions& opt, const config::Config& cfg) {
  std::string error;
  std::fprintf(stderr,
               "bikesimctl calibrate torque-sign: twist the free handlebars back and forth for %.1f s...\n",
               opt.duration_s);
  const auto s = collect(ctx, opt, error);
  if (!s) return error.empty() ? ctx.exit_code : refuse(error);
  if (s->drive_enabled_seen)
    return refuse(
        "the drive is enabled: twisting the bars against the motor is unsafe and hides the sensor's "
        "relation to the steer acceleration; start bikesimd with run.enable_drive = false (e.g. a drop-in "
        "[run] enable_drive = false) and retry");
  const core::TorqueSignEstimate e = core::estimate_torque_sign(s->torque_Nm, s->steer_rad, s->dt_s, 20);
  if (e.accel_std_radps2 < 1.0 || std::abs(e.correlation) < 0.5)
    return refuse(
        fmt::format("no clear relation between T_S and the steer acceleration (std {:.2f} rad/s^2, "
                    "correlation {:.2f}): twist the bars harder, about once a second",
                    e.accel_std_radps2, e.correlation));
  std::printf(
      "T_S = %.4f kg m^2 x steer acceleration (correlation %.2f, %zu samples); eq. 2 with the drive free "
      "expects a negative slope (minus the motor side's inertia): %s\n",
      e.slope_kgm2, e.correlation, e.samples,
      e.agrees_with_eq2() ? "the sign agrees" : "the sensor is INVERTED");
  if (cfg.rig_backend == config::RigBackend::kCan) {
    const double scale = cfg.can_rig.steer_torque_Nm_per_count * (e.agrees_with_eq2() ? 1.0 : -1.0);
    return finish(opt, "torque-sign", fmt::format("[rig.can]\nsteer_torque_Nm_per_count = {}\n", scale));
  }
  const int sign = cfg.virtual_rig.torque_sensor.sign * (e.agrees_with_eq2() ? 1 : -1);
  return finish(opt, "torque-sign", fmt::format("[rig.virtual.torque_sensor]\nsign = {}\n", sign));
}

}  // namespace

int run_calibration(CtlContext& ctx, const CalibrateOptions& opt, bool sign) {
  config::Config cfg;
  try {
    cfg = config::load_config(opt.config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesimctl calibrate: --config: %s\n", e.what());
    return kExitError;
  }
  return sign ? run_torque_sign(ctx, opt, cfg) : run_torque_zero(ctx, opt, cfg);
}

}  // namespace bikesim::ctl
