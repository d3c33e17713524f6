#include "model_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bikesim/config/config.hpp"
#include "bikesim/core/stability.hpp"

namespace bikesim::tools {

SpeedRange parse_speed_range(const std::string& text) {
  const std::string expected = "expected A:B:STEP with 0 <= A <= B <= 100 and STEP > 0, e.g. 0:10:0.5";
  SpeedRange r{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &r.start, &r.stop, &r.step, &tail) != 3 ||
      !std::isfinite(r.start) || !std::isfinite(r.stop) || !std::isfinite(r.step) || r.start < 0.0 ||
      r.stop < r.start || r.stop > 100.0 || !(r.step > 0.0) || (r.stop - r.start) / r.step > 100000.0) {
    throw std::invalid_argument(fmt::format("--speeds '{}': {}", text, expected));
  }
  return r;
}

namespace {

nlohmann::json matrix_json(const core::Matrix2& m) {
  return nlohmann::json::array({{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}});
}

}  // namespace

int run_model(const ModelOptions& options) {
  core::BicycleParameters p = core::BicycleParameters::benchmark();
  if (!options.config_path.empty()) p = config::load_config(options.config_path).parameters;
  const SpeedRange range = parse_speed_range(options.speeds);
  const core::StateSpace ss(p);
  const auto& m = ss.matrices();
  const auto critical = core::critical_speeds(ss);

  nlohmann::json out;
  out["g"] = p.g;
  out["matrices"] = {{"M", matrix_json(m.M)},
                     {"C1", matrix_json(m.C1)},
                     {"K0", matrix_json(m.K0)},
                     {"K2", matrix_json(m.K2)}};
  out["speeds"] = nlohmann::json::array();
  const int n = static_cast<int>(std::floor((range.stop - range.start) / range.step + 1e-9));
  for (int i = 0; i <= n; ++i) {
    const double v = range.start + i * range.step;
    nlohmann::json ev = nlohmann::json::array();
    for (const auto& e : core::roll_steer_eigenvalues(ss, v))
      ev.push_back({{"re", e.real()}, {"im", e.imag()}});
    out["speeds"].push_back({{"v", v}, {"eigenvalues", ev}});
  }
  out["weave_speed_mps"] = critical ? nlohmann::json(critical->weave_mps) : nlohmann::json(nullptr);
  out["capsize_speed_mps"] = critical ? nlohmann::json(critical->capsize_mps) : nlohmann::json(nullptr);

  if (options.json) {
    std::cout << out.dump(1) << "\n";
    return 0;
  }
  std::cout << fmt::format("Whipple bicycle (Meijaard et al. 2007), g = {} N/kg\n", p.g);
  std::cout << "M q'' + v C1 q' + (g K0 + v^2 K2) q = [T_phi, T_delta], q = [phi, delta]\n";
  for (const auto& [name, mat] :
       {std::pair{"M ", m.M}, std::pair{"C1", m.C1}, std::pair{"K0", m.K0}, std::pair{"K2", m.K2}}) {
    std::cout << fmt::format("  {} = [[{:18.14f}, {:18.14f}],\n        [{:18.14f}, {:18.14f}]]\n", name,
                             mat(0, 0), mat(0, 1), mat(1, 0), mat(1, 1));
  }
  std::cout << "\n  v [m/s]   eigenvalues of the roll/steer system [1/s]\n";
  for (const auto& s : out["speeds"]) {
    std::string line = fmt::format("  {:7.3f}  ", s["v"].get<double>());
    for (const auto& e : s["eigenvalues"]) {
      line += fmt::format(" {:9.4f}{:+9.4f}i", e["re"].get<double>(), e["im"].get<double>());
    }
    std::cout << line << "\n";
  }
  if (critical) {
    std::cout << fmt::format("\n  weave speed   v_w = {:.14f} m/s\n  capsize speed v_c = {:.14f} m/s\n",
                             critical->weave_mps, critical->capsize_mps);
    std::cout << "  self-stable (all eigenvalues with negative real part) for v_w < v < v_c\n";
  } else {
    std::cout << "\n  no self-stable speed range in 0..10 m/s\n";
  }
  return 0;
}

}  // namespace bikesim::tools
