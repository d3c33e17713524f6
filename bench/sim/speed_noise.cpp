// bench_speed_noise: how the speed estimate's noise reaches the rider's torque T_delta (eq. 3-4 uses A(v^-)).
// A steady 5 m/s run on the virtual rig (the daemon's Controller + VirtualRig, virtual time, the balance
// rider from a 3 deg roll, seed 1, 10 s) with run.speed_source = "measured" under bikesim's default speed
// handling and under the firmware's (best-fit FOAW + 5-sample average + 0.1 m/s re-discretization,
// rig-facts.md). Baseline in the same run: the same run with the fixed speed. Prints a Markdown table; the
// figures are in the README.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bikesim/config/config.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/sim/rider.hpp"
#include "bikesim/sim/virtual_rig.hpp"

using namespace bikesim;

namespace {

struct Result {
  double torque_std_Nm = 0.0;       // std of T_delta over the run
  double torque_step_std_Nm = 0.0;  // std of the cycle-to-cycle change of T_delta / sqrt(2): its white part
  double speed_std_mps = 0.0;       // std of the model's speed v^+
};

double std_of(const std::vector<double>& v) {
  double mean = 0.0;
  for (double e : v) mean += e;
  mean /= static_cast<double>(v.size());
  double sq = 0.0;
  for (double e : v) sq += (e - mean) * (e - mean);
  return std::sqrt(sq / static_cast<double>(v.size()));
}

Result run(const std::string& extra_toml, double seconds) {
  const std::string toml = "[run]\nspeed_mps = 5.0\ninitial_state_deg = [3.0, 0.0, 0.0, 0.0]\n" + extra_toml +
                           "\n[rig.virtual.rider]\nkind = \"balance\"\n[rig.virtual.speed_profile]\nkind = "
                           "\"constant\"\nconstant_mps = 5.0\n";
  const config::Config cfg = config::parse_config(toml, "bench_speed_noise");
  std::string error;
  sim::VirtualRig rig(cfg.virtual_rig, sim::make_rider(cfg.virtual_rig.rider, error));
  if (!rig.start()) throw std::runtime_error(rig.error());  // controller.begin() requests the enable
  loop::Controller controller(loop::controller_config(cfg), rig);
  controller.begin();
  std::vector<double> torque, steps, speed;
  const auto cycles = static_cast<std::uint64_t>(seconds * cfg.loop.rate_hz);
  double previous = 0.0;
  for (std::uint64_t k = 1; k <= cycles; ++k) {
    loop::CycleTiming t;
    t.cycle = k;
    const core::CycleRecord& r = controller.cycle(t);
    if (k > 1000) {  // after 1 s: the FOAW window and the average are full
      torque.push_back(r.T_delta_Nm);
      steps.push_back((r.T_delta_Nm - previous) / std::sqrt(2.0));
      speed.push_back(r.v_mps);
    }
    previous = r.T_delta_Nm;
  }
  return {std_of(torque), std_of(steps), std_of(speed)};
}

}  // namespace

int main() {
  const double seconds = 10.0;
  const std::string firmware =
      "[simulator]\nspeed_quantum_mps = 0.1\n"
      "[rig.virtual.rear_wheel]\nfoaw_fit = \"best\"\naverage_samples = 5\n";
  const Result fixed = run("speed_source = \"fixed\"\n", seconds);
  const Result measured_default = run("speed_source = \"measured\"\n", seconds);
  const Result measured_firmware = run("speed_source = \"measured\"\n" + firmware, seconds);
  std::printf(
      "| speed (virtual rig, 5 m/s, balance rider, %.0f s) | std T_delta [N m] | cycle-to-cycle std T_delta "
      "[N m] | std v [m/s] |\n|---|---|---|---|\n",
      seconds - 1.0);
  const auto row = [](const char* name, const Result& r) {
    std::printf("| %s | %.5f | %.5f | %.5f |\n", name, r.torque_std_Nm, r.torque_step_std_Nm,
                r.speed_std_mps);
  };
  row("fixed 5 m/s (baseline)", fixed);
  row("measured, default (end-fit FOAW, no average, every change)", measured_default);
  row("measured, firmware (best-fit FOAW, 5-sample average, 0.1 m/s steps)", measured_firmware);
  return 0;
}
