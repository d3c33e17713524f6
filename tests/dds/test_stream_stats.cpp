// Subscriber-side bookkeeping: stale samples, loss from cycle gaps, out of order, rate, windows.
#include <doctest/doctest.h>

#include "bikesim/dds/pose_stream_stats.hpp"

using namespace bikesim;

namespace {
Pose pose_at(std::uint64_t cycle, std::uint64_t stamp_ns) {
  Pose p;
  p.cycle(cycle);
  p.stamp_ns(stamp_ns);
  return p;
}
constexpr std::uint64_t kMs = 1'000'000;
}  // namespace

TEST_CASE("a sample older than the maximum age is stale - a fresh one is live") {
  dds::PoseStreamStats stats({.loop_rate_hz = 1000, .pose_rate_hz = 120, .max_age_ns = 100 * kMs});
  auto fresh = stats.observe(pose_at(0, 1000 * kMs), 1000 * kMs + 50'000);
  CHECK_FALSE(fresh.stale);
  CHECK(fresh.age_us == doctest::Approx(50.0));
  auto old = stats.observe(pose_at(8, 1000 * kMs), 1000 * kMs + 150 * kMs);
  CHECK(old.stale);
  CHECK(old.age_us == doctest::Approx(150'000.0));
  const auto total = stats.total();
  CHECK(total.received == 2);
  CHECK(total.stale == 1);
  CHECK(total.live == 1);
}

TEST_CASE("loss is estimated from cycle gaps of about 1000/120 cycles per pose") {
  dds::PoseStreamStats stats;
  std::uint64_t t = 1'000 * kMs;
  CHECK(stats.observe(pose_at(100, t), t).lost_before == 0);
  CHECK(stats.observe(pose_at(108, t), t).lost_before == 0);  // 8 cycles: next pose
  CHECK(stats.observe(pose_at(117, t), t).lost_before == 0);  // 9 cycles: next pose
  CHECK(stats.observe(pose_at(134, t), t).lost_before == 1);  // 17 cycles: one missing
  CHECK(stats.observe(pose_at(184, t), t).lost_before == 5);  // 50 cycles = 6 steps
  const auto o = stats.observe(pose_at(150, t), t);           // older than the previous one
  CHECK(o.out_of_order);
  CHECK(o.lost_before == 0);
  CHECK(stats.observe(pose_at(192, t), t).lost_before == 0);  // compared with 184, not 150
  const auto total = stats.total();
  CHECK(total.lost == 6);
  CHECK(total.out_of_order == 1);
  CHECK(total.loss_ratio == doctest::Approx(6.0 / (7.0 + 6.0)));
}

TEST_CASE("a late publisher wake-up (one gap long and the next short) is not counted as loss") {
  dds::PoseStreamStats stats;
  const std::uint64_t t = 1'000 * kMs;
  for (std::uint64_t cycle : {100, 113, 117, 125, 133, 142})
    CHECK(stats.observe(pose_at(cycle, t), t).lost_before == 0);
  CHECK(stats.observe(pose_at(167, t), t).lost_before == 2);  // 142 -> 167 = 3 steps
  CHECK(stats.total().lost == 2);
}

TEST_CASE("rate from receive times - windows restart - the total does not") {
  dds::PoseStreamStats stats;
  const std::uint64_t period = 1'000'000'000ULL / 120;
  for (std::uint64_t k = 0; k < 121; ++k)
    stats.observe(pose_at(k * 1000 / 120, k * period), k * period + 20'000);
  auto w = stats.take_window();
  CHECK(w.received == 121);
  CHECK(w.rate_hz == doctest::Approx(120.0).epsilon(1e-3));
  CHECK(w.latency_us.p50 == doctest::Approx(20.0));
  CHECK(w.lost == 0);
  CHECK(stats.take_window().received == 0);
  stats.observe(pose_at(2000, 200 * period), 200 * period);
  CHECK(stats.take_window().received == 1);
  CHECK(stats.total().received == 122);
}

TEST_CASE("nonsense rates are refused") {
  CHECK_THROWS_AS(dds::PoseStreamStats({.loop_rate_hz = 1000, .pose_rate_hz = 0, .max_age_ns = 1}),
                  std::invalid_argument);
  CHECK_THROWS_AS(dds::PoseStreamStats({.loop_rate_hz = 100, .pose_rate_hz = 120, .max_age_ns = 1}),
                  std::invalid_argument);
}
