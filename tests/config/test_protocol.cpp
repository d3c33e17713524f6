// Trial protocols (docs/protocols.md): the shipped examples expand to the documented schedule, random pulses
// are reproducible from the seed and keep their gaps, and every bad input is refused naming the file, the key
// and what is allowed, before anything runs.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "bikesim/config/protocol_file.hpp"
#include "bikesim/core/units.hpp"

using namespace bikesim;

namespace {

const std::string kProtocols = std::string(BIKESIM_SOURCE_DIR) + "/config/protocols/";

config::Config defaults() { return config::parse_config("", "<defaults>"); }

core::TrialSchedule schedule_of(const std::string& text, const std::string& name = "p.toml") {
  return config::schedule_protocol(config::parse_protocol(text, name), defaults());
}

std::string refusal(const std::string& text) {
  try {
    (void)schedule_of(text, "bad.toml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

const char* kPhase = "[[phase]]\nduration_s = 10\nspeed_mps = 4\n";

}  // namespace

TEST_CASE("the shipped roll-perturbation protocol: 3 speeds, 5 random pulses each, gaps and windows kept") {
  const auto file = config::load_protocol(kProtocols + "roll-perturbation-3-speeds.toml");
  const auto s = config::schedule_protocol(file, defaults());
  CHECK(s.total_cycles == 90000);
  std::vector<double> speeds;
  std::vector<core::TrialAction> pulses;
  for (const auto& a : s.actions) {
    if (a.kind == core::TrialActionKind::kSetSpeed) speeds.push_back(a.speed_mps);
    if (a.kind == core::TrialActionKind::kPerturb) pulses.push_back(a);
  }
  CHECK(speeds == std::vector<double>{3.0, 4.0, 4.5});
  REQUIRE(pulses.size() == 15);
  std::set<double> signs;
  for (std::size_t i = 0; i < pulses.size(); ++i) {
    const auto& p = pulses[i];
    CHECK(p.duration_cycles == 100);
    CHECK(std::abs(p.amplitude_Nm) == 20.0);
    signs.insert(p.amplitude_Nm);
    const std::uint64_t phase_start = s.phase_start_cycles.at(p.phase);
    CHECK(p.offset_cycle >= phase_start + 5000);  // window_s = [5, 29]
    CHECK(p.offset_cycle <= phase_start + 29000);
    if (i > 0 && pulses[i - 1].phase == p.phase) {  // min_gap_s = 3 from the end of the previous pulse
      CHECK(p.offset_cycle >= pulses[i - 1].offset_cycle + 100 + 3000);
    }
  }
  CHECK(signs.size() == 2);  // random_sign: both signs drawn
  // Markers: a phase start each and the named one.
  REQUIRE(s.markers.size() == 4);
  CHECK(s.markers[3].name == "end of the last pulse window");
  CHECK(s.markers[3].offset_cycle == 89000);
}

TEST_CASE("random pulses: the same seed gives the same cycles, another seed other cycles") {
  const std::string text =
      std::string("[protocol]\nseed = 5\n") + kPhase +
      "[[phase.pulse]]\namplitude_Nm = 10\ncount = 3\nmin_gap_s = 1\nrandom_sign = true\n";
  const auto a = schedule_of(text), b = schedule_of(text);
  auto other = config::parse_protocol(text, "p.toml");
  other.protocol.seed = 6;
  const auto c = config::schedule_protocol(other, defaults());
  REQUIRE(a.actions.size() == 4);
  bool differs = false;
  for (std::size_t i = 0; i < a.actions.size(); ++i) {
    CHECK(a.actions[i].offset_cycle == b.actions[i].offset_cycle);
    CHECK(a.actions[i].amplitude_Nm == b.actions[i].amplitude_Nm);
    differs = differs || a.actions[i].offset_cycle != c.actions[i].offset_cycle;
  }
  CHECK(differs);
}

TEST_CASE("fixed pulses, half-sine shape, a speed profile, reset and a gap between phases") {
  const auto s = schedule_of(
      "[[phase]]\nduration_s = 2\nspeed_profile = [[0, 3], [1, 4]]\nspeed_update_s = 0.5\nreset = true\n"
      "reset_x0_deg = [2, 0, 0, 0]\n"
      "[[phase.pulse]]\naxis = \"steer\"\nshape = \"half-sine\"\namplitude_Nm = -2\nduration_s = 0.05\n"
      "times_s = [0.5, 1.5]\n"
      "[[phase]]\nstart_s = 3\nduration_s = 1\n");
  CHECK(s.total_cycles == 4000);
  CHECK(s.phase_start_cycles == std::vector<std::uint64_t>{0, 3000});
  std::vector<std::pair<std::uint64_t, double>> speeds;
  std::vector<std::uint64_t> pulses;
  for (const auto& a : s.actions) {
    if (a.kind == core::TrialActionKind::kSetSpeed) speeds.emplace_back(a.offset_cycle, a.speed_mps);
    if (a.kind == core::TrialActionKind::kPerturb) {
      pulses.push_back(a.offset_cycle);
      CHECK(a.axis == core::PulseAxis::kSteer);
      CHECK(a.shape == core::PulseShape::kHalfSine);
      CHECK(a.duration_cycles == 50);
      CHECK(a.amplitude_Nm == -2.0);
    }
  }
  CHECK(s.actions.front().kind == core::TrialActionKind::kReset);
  CHECK(s.actions.front().x0_deg[0] == 2.0);
  // 3 at 0, 3.5 at 0.5 s, 4 at 1 s; held at 4 afterwards: no command at 1.5 s.
  CHECK(speeds == std::vector<std::pair<std::uint64_t, double>>{{0, 3.0}, {500, 3.5}, {1000, 4.0}});
  CHECK(pulses == std::vector<std::uint64_t>{500, 1500});
  CHECK(core::pulse_factor(core::PulseShape::kHalfSine, 0, 50) > 0.0);
  CHECK(core::pulse_factor(core::PulseShape::kHalfSine, 24, 50) ==
        doctest::Approx(std::sin(core::kPi * 24.5 / 50)));
  CHECK(core::pulse_factor(core::PulseShape::kRectangular, 7, 50) == 1.0);
}

TEST_CASE("bad protocols are refused naming the file, the key and what is allowed") {
  const auto check = [](const std::string& text, std::initializer_list<const char*> expected) {
    const std::string e = refusal(text);
    INFO(e);
    CHECK(e.find("bad.toml") != std::string::npos);
    for (const char* x : expected) CHECK(e.find(x) != std::string::npos);
  };
  check(std::string(kPhase) + "speeed_mps = 3\n", {"unknown key 'phase[0].speeed_mps'", "docs/protocols.md"});
  check("[protocol]\nsede = 1\n[[phase]]\nduration_s = 1\n", {"unknown key 'protocol.sede'"});
  check("[[phase]]\nduration_s = -5\n", {"phase[0].duration_s = -5", "(0, 86400]"});
  check("[[phase]]\nspeed_mps = 3\n", {"phase[0].duration_s", "missing"});
  check(std::string(kPhase) + "[[phase]]\nstart_s = 5\nduration_s = 5\n",
        {"phase[1].start_s = 5", "overlaps phase[0]", "must be >= 10"});
  check("[[phase]]\nduration_s = 5\nspeed_mps = 25\n",
        {"phase[0].speed_mps = 25", "[0, 10] m/s", "speed_max_mps"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 500\ntimes_s = [1]\n",
        {"phase[0].pulse[0].amplitude_Nm = 500", "100 N m", "perturb_roll_max_Nm"});
  check(std::string(kPhase) + "[[phase.pulse]]\naxis = \"steer\"\namplitude_Nm = 20\ntimes_s = [1]\n",
        {"phase[0].pulse[0].amplitude_Nm = 20", "perturb_steer_max_Nm"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 10\nduration_s = 5\ntimes_s = [1]\n",
        {"phase[0].pulse[0].duration_s = 5", "perturb_duration_max_s"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 10\ntimes_s = [9.95]\n",
        {"phase[0].pulse[0].times_s[0] = 9.95", "within its phase"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 10\ncount = 5\nmin_gap_s = 3\n",
        {"phase[0].pulse[0].count = 5", "at most 4 pulses"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 10\ntimes_s = [1, 1.05]\n",
        {"phase[0].pulse[0]", "overlaps", "one pulse at a time"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 10\n", {"neither times_s nor count"});
  check(std::string(kPhase) + "[[phase.pulse]]\namplitude_Nm = 10\naxis = \"yaw\"\ntimes_s = [1]\n",
        {"phase[0].pulse[0].axis = \"yaw\"", "roll, steer"});
  check(std::string(kPhase) + "[[marker]]\nname = \"late\"\ntime_s = 11\n",
        {"marker[0].time_s = 11", "[0, 10]"});
  check("[protocol]\nname = \"x\"\n", {"no [[phase]]"});
  check("[[phase]\n", {"line 1"});
}
