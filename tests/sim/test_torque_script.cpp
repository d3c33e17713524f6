// Torque-script loader (the only I/O of hal/sim) and the torque-script rider.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bikesim/sim/rider.hpp"
#include "bikesim/sim/torque_script.hpp"
#include "contains.hpp"

using namespace bikesim::sim;

namespace {
std::string error_of(const std::string& text, std::string_view column = {}) {
  auto r = parse_torque_script(text, "script.csv", column);
  CHECK_FALSE(r.script.has_value());
  return r.error;
}
using bikesim::test::contains;
}  // namespace

TEST_CASE("torque script: t_s,T_Nm parsed, comments, CRLF and blank lines accepted") {
  auto r = parse_torque_script("# a comment\nt_s,T_Nm\r\n0,0\r\n0.5, 1.5\n1.0,-2e-1\n\n", "s.csv");
  REQUIRE(r.script.has_value());
  CHECK(r.script->column == "T_Nm");
  REQUIRE(r.script->t_s.size() == 3);
  CHECK(r.script->t_s[1] == 0.5);
  CHECK(r.script->torque_Nm[1] == 1.5);
  CHECK(r.script->torque_Nm[2] == -0.2);
}

TEST_CASE("torque script: the fig3a log format, default column T_delta_Nm, or a chosen column") {
  auto r = load_torque_script(std::string(BIKESIM_REFERENCE_DIR) + "/fig3a-rig-log.csv");
  REQUIRE_MESSAGE(r.script.has_value(), r.error);
  CHECK(r.script->column == "T_delta_Nm");
  CHECK(r.script->t_s.size() == 3001);
  CHECK(r.script->torque_Nm[0] == doctest::Approx(-0.145680413));
  auto phi = load_torque_script(std::string(BIKESIM_REFERENCE_DIR) + "/fig3a-rig-log.csv", "T_phi_Nm");
  REQUIRE(phi.script.has_value());
  CHECK(phi.script->torque_Nm[0] == 0.0);
}

TEST_CASE("torque script errors name file, line, column and what is allowed") {
  struct Case {
    const char* name;
    const char* text;
    const char* column;  // "" = the default torque column
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"not a number",
       "t_s,T_Nm\n0,1\n0.1,abc\n",
       "",
       {"script.csv:3:2:", "'abc' is not a number", "allowed: a finite decimal number"}},
      {"inf", "t_s,T_Nm\n0,1\n0.1,inf\n", "", {"script.csv:3:2:", "not finite"}},
      {"nan time", "t_s,T_Nm\nnan,1\n", "", {"script.csv:2:1:"}},
      {"repeated time", "t_s,T_Nm\n0,1\n0.2,1\n0.2,3\n", "", {"script.csv:4:1:", "strictly increasing"}},
      {"decreasing time", "t_s,T_Nm\n0,1\n-0.1,1\n", "", {"does not increase"}},
      {"too many fields", "t_s,T_Nm\n0,1,2\n", "", {"script.csv:2:", "3 fields", "has 2"}},
      {"too few fields", "t_s,T_Nm\n0\n", "", {"1 fields"}},
      {"no t_s column", "time,T_Nm\n0,1\n", "", {"script.csv:1:", "'t_s'"}},
      {"no such torque column",
       "t_s,T_Nm\n0,1\n",
       "T_delta_Nm",
       {"no torque column 'T_delta_Nm'", "header: t_s,T_Nm"}},
      {"empty field", "t_s,T_Nm\n0,\n", "", {"script.csv:2:2:"}},
      {"empty file", "", "", {"empty"}},
      {"header only", "t_s,T_Nm\n", "", {"no data rows"}},
  };
  for (const Case& c : cases) {
    INFO("case: " << c.name);
    const std::string e = error_of(c.text, c.column);
    for (const std::string& part : c.expected)
      CHECK_MESSAGE(contains(e, part), "expected '" << part << "' in: " << e);
  }

  auto missing = load_torque_script("/nonexistent/dir/x.csv");
  CHECK_FALSE(missing.script.has_value());
  CHECK(contains(missing.error, "/nonexistent/dir/x.csv"));
  CHECK(contains(missing.error, "does not exist"));
}

TEST_CASE("make_rider: torque-script errors come back as messages, no exception") {
  RiderConfig cfg;
  cfg.kind = RiderConfig::Kind::kTorqueScript;
  std::string error;
  CHECK(make_rider(cfg, error) == nullptr);
  CHECK(contains(error, "torque_script_path"));
  const std::string path = std::string(BIKESIM_BINARY_DIR) + "/sim_bad_script.csv";
  { std::ofstream(path) << "t_s,T_Nm\n0,1\n0.1,x\n"; }
  cfg.torque_script_path = path;
  error.clear();
  CHECK(make_rider(cfg, error) == nullptr);
  CHECK(contains(error, path + ":3:2:"));
  std::remove(path.c_str());
}

TEST_CASE("torque-script rider: linear interpolation, 0 outside the script, restart after reset") {
  auto r = parse_torque_script("t_s,T_Nm\n0,0\n1,2\n3,-2\n", "s");
  REQUIRE(r.script.has_value());
  TorqueScriptRider rider(*r.script, 1.0);
  RiderView view;
  CHECK(rider.torque(0.0, view) == 0.0);
  CHECK(rider.torque(0.25, view) == doctest::Approx(0.5));
  CHECK(rider.torque(1.0, view) == doctest::Approx(2.0));
  CHECK(rider.torque(2.0, view) == doctest::Approx(0.0));
  CHECK(rider.torque(2.5, view) == doctest::Approx(-1.0));
  CHECK(rider.torque(3.0, view) == doctest::Approx(-2.0));
  CHECK(rider.torque(3.001, view) == 0.0);
  CHECK(rider.torque(0.5, view) == doctest::Approx(1.0));  // time went back
  TorqueScriptRider scaled(*r.script, -2.0);
  CHECK(scaled.torque(0.5, view) == doctest::Approx(-2.0));
  CHECK(scaled.torque(-1.0, view) == 0.0);
}

TEST_CASE("balance rider: sees roll with the configured delay, damps the handlebar, saturates") {
  RiderConfig cfg;
  cfg.kind = RiderConfig::Kind::kBalance;
  cfg.balance_delay_s = 0.01;
  cfg.balance_roll_gain_Nm_per_rad = 10.0;
  cfg.balance_roll_rate_gain_Nm_per_radps = 0.0;
  cfg.balance_steer_rate_damping_Nm_per_radps = 1.0;
  cfg.balance_torque_limit_Nm = 5.0;
  BalanceRider rider(cfg);
  RiderView v;
  double T = 0.0;
  for (int k = 0; k <= 20; ++k) {
    v.bicycle.roll_rad = 0.001 * k;  // roll grows 1 mrad per ms
    T = rider.torque(0.001 * k, v);
    if (k == 5) CHECK(T == 0.0);  // nothing seen yet that is 10 ms old: upright
  }
  CHECK(T == doctest::Approx(10.0 * 0.010));  // at k = 20 it sees k = 10
  v.handlebar_rate_radps = 2.0;
  CHECK(rider.torque(0.021, v) == doctest::Approx(10.0 * 0.011 - 2.0));
  v.bicycle.roll_rad = 10.0;
  for (int k = 22; k < 60; ++k) T = rider.torque(0.001 * k, v);
  CHECK(T == 5.0);
}

TEST_CASE("balance rider: the delay holds at a 10 kHz loop rate, beyond 1024 cycles") {
  RiderConfig cfg;
  cfg.kind = RiderConfig::Kind::kBalance;
  cfg.balance_delay_s = 0.5;  // 5000 cycles of 0.1 ms
  cfg.balance_roll_gain_Nm_per_rad = 10.0;
  cfg.balance_roll_rate_gain_Nm_per_radps = 0.0;
  cfg.balance_steer_rate_damping_Nm_per_radps = 0.0;
  BalanceRider rider(cfg);
  RiderView v;
  double before = -1.0;
  double after = -1.0;
  for (int k = 0; k <= 7000; ++k) {
    const double t_s = 1e-4 * k;
    v.bicycle.roll_rad = t_s >= 0.1 ? 0.2 : 0.0;  // a roll step at 0.1 s
    const double T = rider.torque(t_s, v);
    if (k == 5900) before = T;  // 0.59 s: sees 0.09 s, before the step
    if (k == 6100) after = T;   // 0.61 s: sees 0.11 s, after it
  }
  CHECK(before == 0.0);
  CHECK(after == doctest::Approx(10.0 * 0.2));
}
