// bikesimctl calibrate torque-zero / torque-sign against a real bikesimd on the virtual rig (processes,
// shared-memory ring): the offset of a biased sensor, an inverted sensor detected, --write as a drop-in the
// loader reads back, and the refusals (RUNNING, drive enabled) that change nothing.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bikesim/config/config.hpp"
#include "bikesim/core/units.hpp"
#include "daemon_fixture.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

using Ctl = ProgramRun;

Ctl calibrate(const DaemonFiles& files, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {bikesimctl_path(), "--ring", files.ring, "calibrate"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--config", files.config, "--duration-s", "2"});
  return run_program(argv, 60s, "ctl-calibrate");
}

// Starts bikesimd on `files`, runs `calibrate <method> --write`, and checks that it is refused (exit 4) with
// every text of `expected` in its output, and that nothing was written.
void check_refused(const DaemonFiles& files, const std::string& method,
                   const std::vector<std::string>& expected) {
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.dir + "/daemon.log");
  REQUIRE(wait_for_path(files.socket, 60s));
  const Ctl r = calibrate(files, {method, "--write"});
  INFO(method, ": ", r.output);
  CHECK(r.status == 4);
  for (const std::string& text : expected) CHECK_MESSAGE(contains(r.output, text), "expected '", text, "'");
  CHECK_FALSE(std::filesystem::exists(files.config + ".d"));
}

// The number after `label` in `text` (NaN when absent).
double number_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  return at == std::string::npos ? NAN : std::stod(text.substr(at + label.size()));
}

// A rider twisting the free bars: T = 1 N m cos(2 pi 1.5 t) for 120 s (bounded steer: the angle stays within
// 2 A / (I w^2) = 15 deg of its start with the 0.0828 kg m^2 assembly).
std::string twist_script(const std::string& dir) {
  const std::string path = dir + "/twist.csv";
  std::ofstream out(path);
  out << "t_s,T_Nm\n";
  for (int i = 0; i <= 12000; ++i)
    out << i * 0.01 << "," << std::cos(2.0 * bikesim::core::kPi * 1.5 * i * 0.01) << "\n";
  return path;
}

}  // namespace

TEST_CASE("calibrate torque-zero: the offset of a biased sensor, --write into a drop-in the loader reads") {
  DaemonFiles files("[run]\nautostart = false\n[rig.virtual.torque_sensor]\ntorque_offset_Nm = 0.4\n");
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.dir + "/daemon.log");
  REQUIRE(wait_for_path(files.socket, 60s));
  const Ctl printed = calibrate(files, {"torque-zero"});
  INFO(printed.output);
  CHECK(printed.status == 0);
  CHECK(number_after(printed.output, "torque offset ") == doctest::Approx(0.4).epsilon(0.02));
  CHECK(std::abs(number_after(printed.output, "torque_offset_Nm = ")) < 0.01);  // 0.4 - 0.4 (+- the noise)
  CHECK_FALSE(std::filesystem::exists(files.config + ".d"));                    // printed only

  const Ctl written = calibrate(files, {"torque-zero", "--write"});
  INFO(written.output);
  CHECK(written.status == 0);
  const std::string drop_in = files.config + ".d/50-torque-zero.toml";
  REQUIRE(std::filesystem::exists(drop_in));
  const auto cfg = bikesim::config::load_config(files.config);
  CHECK(std::abs(cfg.virtual_rig.torque_sensor.torque_offset_Nm) < 0.01);
  REQUIRE(cfg.drop_ins.size() == 1);
  // A second --write keeps the first as .prev.
  CHECK(calibrate(files, {"torque-zero", "--write"}).status == 0);
  CHECK(std::filesystem::exists(drop_in + ".prev"));
}

TEST_CASE(
    "calibrate: refused while RUNNING, and torque-sign refused with the drive enabled, nothing written") {
  DaemonFiles running;  // autostart: RUNNING
  check_refused(running, "torque-zero", {"RUNNING", "nothing changed"});
  DaemonFiles ready("[run]\nautostart = false\n");  // READY: the drive holds the bars
  check_refused(ready, "torque-sign", {"the drive is enabled"});
}

TEST_CASE(
    "calibrate torque-sign: with the drive disabled, a twist shows eq. 2's sign, and an inverted sensor") {
  for (const int sign : {1, -1}) {
    CAPTURE(sign);
    DaemonFiles files;
    const std::string script = twist_script(files.dir);
    {
      std::ofstream f(files.config, std::ios::app);
      f << "[run]\nenable_drive = false\n[rig.virtual.torque_sensor]\nsign = " << sign << "\n"
        << "[rig.virtual.rider]\nkind = \"torque-script\"\ntorque_script_path = \"" << script << "\"\n";
    }
    ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.dir + "/daemon.log");
    REQUIRE(wait_for_path(files.socket, 60s));
    const Ctl r = calibrate(files, {"torque-sign"});
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(contains(r.output, sign == 1 ? "the sign agrees" : "the sensor is INVERTED"));
    CHECK(contains(r.output, "sign = 1"));  // the corrected value either way
  }
}
