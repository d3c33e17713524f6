#include <doctest/doctest.h>

#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/config/rig_id.hpp"
#include "bikesim/config/schema.hpp"
#include "bikesim/platform/input_file.hpp"
#include "config_test_support.hpp"

using bikesim::config::Config;
using bikesim::config::ConfigError;
using bikesim::config::parse_config;
using bikesim::config::testing::contains;
using bikesim::config::testing::error_of;

TEST_CASE("defaults: an empty file is the benchmark bicycle on the virtual rig at 5 m/s, 1 kHz") {
  const Config c = parse_config("", "empty.toml");
  CHECK(name_of(c.rig_backend) == "virtual");
  CHECK(c.run.speed_mps == 5.0);
  CHECK(c.loop.rate_hz == 1000.0);
  CHECK(c.simulator.dt_s == doctest::Approx(0.001));
  CHECK(c.parameters.mB == 85.0);
  CHECK_FALSE(c.effective.empty());
}

TEST_CASE("the shipped config files are valid") {
  for (const char* name : {"virtual.toml", "rig.toml"}) {
    INFO(name);
    const Config c = bikesim::config::load_config(std::string(BIKESIM_SOURCE_DIR) + "/config/" + name);
    CHECK(c.loop.rate_hz == 1000.0);
  }
}

TEST_CASE("unknown keys are errors that name the key (typos never pass)") {
  CHECK(contains(error_of("[loop]\nrate_hzz = 1000\n"), "loop.rate_hzz"));
  CHECK(contains(error_of("[lop]\nrate_hz = 1000\n"), "'lop'"));
  CHECK(contains(error_of("[rig.virtual.rider]\nkind = \"balance\"\nbalance_gain = 3\n"),
                 "rig.virtual.rider.balance_gain"));
}

TEST_CASE("out-of-range and wrongly typed values name the key, the value and the allowed range") {
  const std::string e = error_of("[loop]\npriority = 120\n");
  CHECK(contains(e, "loop.priority"));
  CHECK(contains(e, "120"));
  CHECK(contains(e, "[1, 99]"));
  CHECK(contains(error_of("[loop]\nrate_hz = \"fast\"\n"), "must be a number"));
  CHECK(contains(error_of("[run]\nspeed_mps = nan\n"), "run.speed_mps"));
  CHECK(contains(error_of("[run]\nspeed_source = \"gps\"\n"), "must be one of fixed, measured"));
  CHECK(contains(error_of("[ipc]\nring_slots = 3000\n"), "power of two"));
  CHECK(contains(error_of("[run]\ninitial_state_deg = [1, 2, 3]\n"), "array of 4 numbers"));
  CHECK(contains(error_of("[run]\ninitial_state_deg = [40, 0, 0, 0]\n"), "fall_roll_deg"));
  CHECK(contains(error_of("[loop\n"), "not valid TOML"));
}

// The rig keys' own ranges, once the rig checks' too (tests/sim test_components fed these structs to
// check_virtual_rig): now the schema's alone, read by the loader, with the range the docs show.
TEST_CASE("out-of-range rig keys are refused by the loader naming the key and the schema's range") {
  const auto allowed = [](std::string_view table, std::string_view key) {
    return bikesim::config::allowed_text(bikesim::config::key_of(table, key));
  };
  std::string e = error_of("[rig.virtual.steering]\nupper_inertia_kgm2 = -1\n");
  CHECK(contains(e, "rig.virtual.steering.upper_inertia_kgm2 = -1"));
  CHECK(contains(e, "[1e-06, 10]"));  // kInertiaMinKgm2
  e = error_of("[rig.virtual]\nsub_step_rate_hz = 1000\n");
  CHECK(contains(e, "rig.virtual.sub_step_rate_hz = 1000"));
  CHECK(contains(e, "[10000, 1000000]"));
  CHECK(contains(error_of("[rig.virtual.drive]\ntorque_limit_Nm = nan\n"),
                 "rig.virtual.drive.torque_limit_Nm"));
  // The drift that was: check_virtual_rig allowed (0, 100], the schema and the docs [0.01, 100].
  e = error_of("[rig.virtual.drive]\ntorque_limit_Nm = 0.005\n");
  CHECK(contains(e, "rig.virtual.drive.torque_limit_Nm = 0.005"));
  CHECK(allowed("rig.virtual.drive", "torque_limit_Nm") == "[0.01, 100]");
  CHECK(contains(e, "[0.01, 100]"));
  e = error_of("[rig.virtual.steering]\nend_stop_angle_deg = 0.5\n");  // once also (0, pi] rad
  CHECK(contains(e, "rig.virtual.steering.end_stop_angle_deg = 0.5"));
  CHECK(contains(e, allowed("rig.virtual.steering", "end_stop_angle_deg")));
}

TEST_CASE("[model.parameters] needs all 26 keys, each finite and physical") {
  std::string full = "[model.parameters]\n";
  for (const auto& f : bikesim::core::BicycleParameters::fields()) {
    full +=
        std::string(f.name) + " = " + std::to_string(bikesim::core::BicycleParameters{}.*(f.member)) + "\n";
  }
  CHECK_NOTHROW((void)parse_config(full, "full.toml"));
  std::string missing = full;
  missing.erase(missing.find("mB = "), missing.find('\n', missing.find("mB = ")) - missing.find("mB = ") + 1);
  CHECK(contains(error_of(missing), "mB"));
  CHECK(contains(error_of(full + "mX = 1\n"), "model.parameters.mX"));
  std::string negative = full;
  negative.replace(negative.find("mH = "), 5, "mH = -");
  CHECK(contains(error_of(negative), "'mH'"));
}

TEST_CASE("virtual rig sections map onto the hal/sim config") {
  const Config c = parse_config(
      "[rig.virtual]\nseed = 7\n[rig.virtual.rider]\nkind = \"balance\"\nbalance_delay_s = 0.1\n"
      "[rig.virtual.speed_profile]\nkind = \"table\"\ntable_t_s = [0, 1]\ntable_v_mps = [3, 5]\n",
      "virtual.toml");
  CHECK(c.virtual_rig.seed == 7);
  CHECK(c.virtual_rig.rider.kind == bikesim::config::RiderConfig::Kind::kBalance);
  CHECK(c.virtual_rig.rider.balance_delay_s == 0.1);
  CHECK(c.virtual_rig.speed_profile.table_size == 2);
  CHECK(contains(
      error_of("[rig.virtual.speed_profile]\nkind = \"table\"\ntable_t_s = [1, 0]\ntable_v_mps = [3, 5]\n"),
      "strictly increasing"));
  CHECK(contains(error_of("[rig.virtual.rider]\nkind = \"torque-script\"\n"), "torque_script_path"));
}

TEST_CASE("dds.rig_id: the host name by default, 1..64 printable ASCII bytes, else an error naming the key") {
  const auto c = bikesim::config::parse_config("", "test.toml");
  CHECK(c.dds.rig_id == bikesim::config::host_rig_id());
  CHECK(bikesim::config::rig_id_problem(c.dds.rig_id).empty());
  CHECK(bikesim::config::parse_config("[dds]\nrig_id = \"lab-rig-2\"\n", "test.toml").dds.rig_id ==
        "lab-rig-2");
  CHECK(bikesim::config::parse_config("[dds]\nrig_id = \"" + std::string(64, 'r') + "\"\n", "t.toml")
            .dds.rig_id.size() == 64);
  const std::string empty = error_of("[dds]\nrig_id = \"\"\n");
  CHECK(contains(empty, "dds.rig_id"));
  CHECK(contains(empty, "must not be empty"));
  CHECK(contains(error_of("[dds]\nrig_id = \"" + std::string(65, 'r') + "\"\n"), "at most 64 bytes"));
  CHECK(contains(error_of("[dds]\nrig_id = \"rig one\"\n"), "printable ASCII"));
  CHECK(contains(error_of("[dds]\nrig_id = \"rig\\u00e9\"\n"), "printable ASCII"));
  CHECK(contains(error_of("[dds]\nrig_id = \"a\\tb\"\n"), "printable ASCII"));
  CHECK(contains(error_of("[dds]\nrig_id = 7\n"), "must be a string"));
}

TEST_CASE("an error's excerpt of a long value never cuts a UTF-8 character in half") {
  std::string value = "a";
  for (int i = 0; i < 100; ++i) value += "\xc3\xa9";  // e-acute, two bytes: byte 80 is in the middle of one
  const std::string excerpt = bikesim::platform::excerpt_for_message(value, 80);
  CHECK(excerpt.rfind("a\xc3\xa9", 0) == 0);
  CHECK(excerpt.find("... (201 bytes)") == 79);  // 79 whole bytes (a + 39 characters), then the size
  CHECK(bikesim::platform::utf8_prefix(value, 80).size() == 79);
  CHECK(bikesim::platform::utf8_prefix(value, 81).size() == 81);
  CHECK(bikesim::platform::utf8_prefix("abc", 80) == "abc");
}
