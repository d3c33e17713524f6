#include "sweep_command.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "bikesim/core/units.hpp"
#include "bikesim/ipc/run_folder.hpp"
#include "bikesim/sim/config_names.hpp"
#include "trial_simulate.hpp"

namespace bikesim::tools {

namespace {

struct Point {
  TrialSimOptions options;
  std::optional<double> speed;
  std::string config;
  std::optional<unsigned long long> seed;
  std::optional<double> delay;
};

template <class T>
std::vector<std::optional<T>> axis(const std::vector<T>& values) {
  if (values.empty()) return {std::nullopt};
  return {values.begin(), values.end()};
}

std::vector<Point> grid(const SweepOptions& o) {
  std::vector<Point> points;
  const std::vector<std::string> configs =
      o.config_paths.empty() ? std::vector<std::string>{""} : o.config_paths;
  for (const auto& config : configs)
    for (const auto& speed : axis(o.speeds_mps))
      for (const auto& seed : axis(o.seeds))
        for (const auto& rider : o.riders)
          for (const auto& delay : sim::rider_from_name(rider) == sim::RiderConfig::Kind::kBalance
                                       ? axis(o.rider_delays_s)
                                       : axis(std::vector<double>{})) {
            Point p{{}, speed, config, seed, delay};
            TrialSimOptions& t = p.options;
            t.protocol_path = o.protocol_path;
            t.config_path = config;
            t.out_dir = fmt::format("{}/point-{:04}", o.out_dir, points.size() + 1);
            t.subject = fmt::format("sweep point {}", points.size() + 1);
            t.rider.rider = rider;
            t.rider.balance_delay_s = delay;
            t.rider.seed = seed;
            if (seed) t.protocol_seed = *seed;
            t.speed_mps = speed;
            t.quiet = true;
            points.push_back(std::move(p));
          }
  return points;
}

std::string summary_row(const Point& p, const TrialSimResult& r, std::size_t index) {
  const auto& s = r.stats;
  const double n = static_cast<double>(std::max<std::uint64_t>(1, s.rows));
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", index + 1,
                     ipc::csv_field(std::filesystem::path(p.options.out_dir).filename().string()),
                     p.speed ? fmt::format("{}", *p.speed) : "", ipc::csv_field(p.config),
                     p.seed ? std::to_string(*p.seed) : "", p.options.rider.rider,
                     p.delay ? fmt::format("{}", *p.delay) : "", r.final_state,
                     r.stats.fallen_at_s ? fmt::format("{}", *r.stats.fallen_at_s) : "", s.rows,
                     std::sqrt(s.sum_phi2 / n) * core::kDegPerRad, s.max_abs_phi_rad * core::kDegPerRad,
                     std::sqrt(s.sum_delta2 / n) * core::kDegPerRad);
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  if (o.out_dir.empty()) throw std::invalid_argument("--out DIR is required");
  std::vector<Point> points = grid(o);
  std::vector<PreparedTrial> prepared;
  for (const Point& p : points) prepared.push_back(prepare_trial(p.options));  // every point checked first
  if (std::filesystem::exists(o.out_dir) && !o.force)
    throw std::invalid_argument(
        "--out " + o.out_dir +
        " exists; a sweep folder is never overwritten (choose a new --out, or --force)");
  for (auto& p : points) p.options.force = o.force;
  std::filesystem::create_directories(o.out_dir);

  std::vector<std::string> rows(points.size());
  std::vector<std::string> errors(points.size());
  std::atomic<std::size_t> next{0};
  std::mutex print;
  const unsigned jobs = std::max(1u, o.jobs ? o.jobs : std::thread::hardware_concurrency());
  auto worker = [&] {
    for (std::size_t i = next++; i < points.size(); i = next++) {
      try {
        const TrialSimResult r = run_prepared_trial(prepared[i], points[i].options);
        rows[i] = summary_row(points[i], r, i);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
      if (!o.quiet) {
        const std::lock_guard lock(print);
        std::fprintf(stderr, "bikesim sweep: point %zu/%zu %s%s\n", i + 1, points.size(),
                     points[i].options.out_dir.c_str(), errors[i].empty() ? "" : (": " + errors[i]).c_str());
      }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < std::min<std::size_t>(jobs, points.size()); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  std::ofstream summary(o.out_dir + "/summary.csv");
  summary << "point,dir,speed_mps,config,seed,rider,rider_delay_s,final_state,fallen_at_s,rows,rms_phi_deg,"
             "max_abs_phi_deg,rms_delta_deg\n";
  int failed = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (errors[i].empty()) {
      summary << rows[i];
    } else {
      ++failed;
    }
  }
  summary.close();
  if (!summary) throw std::runtime_error("cannot write " + o.out_dir + "/summary.csv");
  if (!o.quiet)
    std::fprintf(stderr, "bikesim sweep: %zu points on %u threads, %d failed; summary in %s/summary.csv\n",
                 points.size(), jobs, failed, o.out_dir.c_str());
  return failed ? 1 : 0;
}

}  // namespace bikesim::tools
