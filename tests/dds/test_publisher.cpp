// PosePublisher in this process (its own thread) with scripted sources, read back by a PoseSubscriber here.
// Intra-process delivery is off, so the samples go through the loopback transport like between processes.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "bikesim/dds/pose_publisher.hpp"
#include "bikesim/dds/subscribers.hpp"
#include "synthetic_source.hpp"

using namespace bikesim;
using namespace std::chrono_literals;

namespace {
dds::PosePublisherOptions options_for(std::uint32_t domain) {
  dds::PosePublisherOptions o;
  o.participant.domain_id = domain;
  o.participant.require_loopback_only = true;
  return o;
}
bool any_record(core::CycleRecord& r) {
  r = dds::testing::synthetic_record(1);
  return true;
}
}  // namespace

TEST_CASE("PosePublisher refuses a missing source and nonsense rates before creating any DDS entity") {
  CHECK_THROWS_AS(dds::PosePublisher(options_for(120), dds::SampleSource{}), std::invalid_argument);
  auto o = options_for(120);
  o.pose_rate_hz = 0;
  CHECK_THROWS_AS(dds::PosePublisher(o, any_record), std::invalid_argument);
  o.pose_rate_hz = 120;
  o.status_rate_hz = 500;
  CHECK_THROWS_AS(dds::PosePublisher(o, any_record), std::invalid_argument);
  o.status_rate_hz = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(dds::PosePublisher(o, any_record), std::invalid_argument);
}

TEST_CASE(
    "a sample whose cycle did not advance is not published again - no sample means nothing is written") {
  std::atomic<int> calls{0};
  auto stuck = [&](core::CycleRecord& r) {
    r = dds::testing::synthetic_record(42);  // the daemon stopped: the newest sample stays the same
    return ++calls > 3;                      // and the first three ticks have no sample at all
  };
  dds::PosePublisher pub(options_for(121), stuck);
  pub.start();
  CHECK(pub.running());
  std::this_thread::sleep_for(300ms);
  pub.stop();
  CHECK_FALSE(pub.running());
  const auto s = pub.stats();
  CHECK(s.no_sample_ticks == 3);
  CHECK(s.poses_written == 1);
  CHECK(s.repeated_sample_ticks + s.no_sample_ticks + s.poses_written == s.ticks);
  CHECK(s.statuses_written >= 1);
  CHECK(s.write_failures == 0);
  const auto ticks = s.ticks;
  std::this_thread::sleep_for(50ms);
  CHECK(pub.stats().ticks == ticks);  // stopped means stopped
  pub.stop();                         // idempotent
}

TEST_CASE(
    "pitch: the sample's own pitch is sent unless it is missing (NaN) - then the callback computes it") {
  std::atomic<std::uint64_t> cycle{0};
  std::atomic<bool> with_pitch{true};
  auto source = [&](core::CycleRecord& r) {
    r = dds::testing::synthetic_record(++cycle);
    r.stamp_ns = dds::testing::clock_ns(CLOCK_REALTIME);
    if (with_pitch) r.pitch_rad = 0.25;
    return true;
  };
  std::atomic<int> pitch_calls{0};
  auto pitch = [&](double roll, double steer, double guess) {
    ++pitch_calls;
    return 1.0 + roll + steer + 0.0 * guess;
  };
  dds::PoseSubscriber sub({.participant = options_for(122).participant, .depth = 64});
  dds::PosePublisher pub(options_for(122), source, {}, pitch);
  pub.start();
  dds::ReceivedPose r;
  REQUIRE(sub.take(r, 5s));
  CHECK(r.pose.pitch_rad() == 0.25);
  CHECK(pitch_calls == 0);
  with_pitch = false;
  // Samples written before the switch may still be queued: skip them.
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  do {
    REQUIRE(sub.take(r, 5s));
  } while (r.pose.pitch_rad() == 0.25 && std::chrono::steady_clock::now() < deadline);
  const auto rec = dds::testing::synthetic_record(r.pose.cycle());
  CHECK(r.pose.pitch_rad() == 1.0 + rec.phi_rad + rec.delta_rad);
  CHECK(pitch_calls > 0);
  pub.stop();
}
