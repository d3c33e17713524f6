// Publisher and subscriber in two real processes (bikesim-dds-testpub = the daemon's PosePublisher on a
// synthetic 1 kHz source), inside one network namespace with only lo. Each test case uses a domain id of its
// own.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "bikesim/dds/pose_mapping.hpp"
#include "bikesim/dds/pose_stream_stats.hpp"
#include "bikesim/dds/subscribers.hpp"
#include "child_process.hpp"
#include "dds_output.hpp"
#include "json_shape.hpp"
#include "synthetic_source.hpp"

using namespace bikesim;
using namespace std::chrono_literals;
using bikesim::test::ChildProcess;
using bikesim::test::json_shape;
using bikesim::test::JsonShape;

// A subscriber's reader lives in its participant (deleted with it): neither may be copied or moved, so that
// no second object ever deletes or reads through the same entities.
static_assert(!std::is_copy_constructible_v<dds::PoseSubscriber> &&
              !std::is_move_constructible_v<dds::PoseSubscriber>);
static_assert(!std::is_copy_assignable_v<dds::StatusSubscriber> &&
              !std::is_move_assignable_v<dds::StatusSubscriber>);
static_assert(!std::is_copy_constructible_v<dds::Participant> &&
              !std::is_move_constructible_v<dds::Participant>);

namespace {

ChildProcess start_testpub(std::uint32_t domain, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{BIKESIM_DDS_TESTPUB, "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ChildProcess(bikesim::test::PipeOutput{.with_stderr = false}, argv);  // stderr stays in the test log
}

// The next JSON line of `type` on the child's stdout (Fast DDS may log other lines there); null on
// timeout/EOF.
nlohmann::json read_json(ChildProcess& child, const std::string& type, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto line = child.read_line(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
    if (line.empty()) break;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("type", "") == type) return j;
    MESSAGE("testpub: " << line);
  }
  return nullptr;
}

void expect_ready(ChildProcess& child) {
  REQUIRE_MESSAGE(read_json(child, "ready", 10s).is_object(), "testpub did not start");
}

dds::ParticipantOptions local(std::uint32_t domain) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.require_loopback_only = true;
  return o;
}

// The keys and kinds of bikesimctl's JSON lines (pose, dds-status): what users' scripts read.
const JsonShape kPoseLine{{"type", "string"},
                          {"rig_id", "string"},
                          {"stamp_ns", "unsigned"},
                          {"cycle", "unsigned"},
                          {"x_m", "double"},
                          {"y_m", "double"},
                          {"pitch_rad", "double"},
                          {"yaw_rad", "double"},
                          {"roll_rad", "double"},
                          {"steer_rad", "double"},
                          {"rear_wheel_angle_rad", "double"},
                          {"speed_mps", "double"},
                          {"age_us", "double"},
                          {"stale", "boolean"},
                          {"lost_before", "unsigned"},
                          {"sequence_number", "unsigned"}};
const JsonShape kSummaryLine{
    {"type", "string"},          {"rig_id", "string"},         {"lost_in_transport", "unsigned"},
    {"received", "unsigned"},    {"live", "unsigned"},         {"stale", "unsigned"},
    {"lost", "unsigned"},        {"out_of_order", "unsigned"}, {"loss_ratio", "double"},
    {"rate_hz", "double"},       {"latency_us.p50", "double"}, {"latency_us.p99", "double"},
    {"latency_us.max", "double"}};
const JsonShape kStatusLine{{"type", "string"},
                            {"rig_id", "string"},
                            {"stamp_ns", "unsigned"},
                            {"state", "unsigned"},
                            {"state_name", "string"},
                            {"fault_code", "unsigned"},
                            {"fault_text", "string"},
                            {"speed_mps", "double"},
                            {"cycles", "unsigned"},
                            {"overruns", "unsigned"},
                            {"uptime_s", "double"},
                            {"wake_latency_us.p50", "double"},
                            {"wake_latency_us.p99", "double"},
                            {"wake_latency_us.max", "double"}};

}  // namespace

TEST_CASE("poses from another process: strictly increasing cycles - values of the source - 120 Hz") {
  auto pub = start_testpub(110);
  expect_ready(pub);
  dds::PoseSubscriber sub({.participant = local(110), .depth = 64});
  const auto solver = dds::testing::benchmark_pitch_solver();

  constexpr int kSamples = 240;  // 2 s
  std::vector<dds::ReceivedPose> got;
  while (got.size() < kSamples) {
    dds::ReceivedPose r;
    REQUIRE_MESSAGE(sub.take(r, 5s), "no pose within 5 s after " << got.size() << " samples");
    got.push_back(r);
  }
  dds::PoseStreamStats stats;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& p = got[i].pose;
    stats.observe(p, got[i].receive_realtime_ns);
    if (i > 0) REQUIRE(p.cycle() > got[i - 1].pose.cycle());
    // The pose equals the source sample of its cycle (stamp_ns is the publisher's clock; pitch from the
    // solver).
    const auto rec = dds::testing::synthetic_record(p.cycle());
    const auto expected = dds::pose_from_record(rec, p.pitch_rad());
    CHECK(p.x_m() == expected.x_m());
    CHECK(p.y_m() == expected.y_m());
    CHECK(p.yaw_rad() == expected.yaw_rad());
    CHECK(p.roll_rad() == expected.roll_rad());
    CHECK(p.steer_rad() == expected.steer_rad());
    CHECK(p.rear_wheel_angle_rad() == expected.rear_wheel_angle_rad());
    CHECK(p.speed_mps() == expected.speed_mps());
    const auto pitch = solver.solve(rec.phi_rad, rec.delta_rad, 0.3141592653589793);
    REQUIRE(pitch.converged);
    CHECK(p.pitch_rad() == doctest::Approx(pitch.pitch_rad).epsilon(1e-9));
  }
  pub.signal(SIGTERM);
  const auto js = read_json(pub, "publisher_stats", 5s);
  CHECK(pub.wait() == 0);
  REQUIRE(js.is_object());
  const auto missed = js["missed_deadlines"].get<std::uint64_t>();

  // Rate over the run from the publisher's stamps (absolute 120 Hz deadlines). Never faster than 120 Hz
  // (no catch-up bursts). The 120 Hz +- 2 % and the loss bound are asserted when the publisher kept
  // its schedule; a normal-priority thread on an overloaded machine can miss deadlines (it then skips them
  // and says so in missed_deadlines), which is reported, not failed (no timing asserts on this noisy
  // machine).
  const double span_s = static_cast<double>(got.back().pose.stamp_ns() - got.front().pose.stamp_ns()) / 1e9;
  const double rate_hz = (kSamples - 1) / span_s;
  const auto total = stats.total();
  CHECK(rate_hz <= 120.0 * 1.02);
  CHECK(total.out_of_order == 0);
  if (missed == 0) {
    CHECK(rate_hz == doctest::Approx(120.0).epsilon(0.02));
    CHECK(total.loss_ratio <= 0.02);
  }
  MESSAGE("rate " << rate_hz << " Hz, lost " << total.lost << ", publisher missed deadlines " << missed
                  << ", latency p50 " << total.latency_us.p50 << " us p99 " << total.latency_us.p99 << " us");
  CHECK(js["write_failures"] == 0);
  CHECK(js["poses_written"].get<std::uint64_t>() >= kSamples);
}

TEST_CASE("a late joiner gets the last Status at once (RELIABLE + TRANSIENT_LOCAL)") {
  // Status every 20 s: the first is written at start, so what the late subscriber gets must be that stored
  // one.
  auto pub = start_testpub(111, {"--status-hz", "0.05", "--fault-code", "7"});
  expect_ready(pub);
  std::this_thread::sleep_for(1s);
  const auto join_ns = dds::testing::clock_ns(CLOCK_REALTIME);
  dds::StatusSubscriber sub(local(111));
  Status s;
  REQUIRE_MESSAGE(sub.take(s, 5s), "no status for the late joiner");
  CHECK(s.stamp_ns() < join_ns);
  CHECK(s.state_name().to_string() == "RUNNING");
  CHECK(s.fault_code() == 7);
  CHECK(s.fault_text().to_string() == "synthetic fault 7");
  CHECK(s.speed_mps() > 0.0);
  CHECK_FALSE(sub.take(s, 300ms));  // and nothing else until the next one in 20 s
}

TEST_CASE("back-dated samples are reported stale - not live") {
  auto pub = start_testpub(112, {"--stamp-offset-ms", "500"});
  expect_ready(pub);
  dds::PoseSubscriber sub({.participant = local(112), .depth = 16});
  dds::PoseStreamStats stats({.loop_rate_hz = 1000, .pose_rate_hz = 120, .max_age_ns = 100'000'000});
  for (int i = 0; i < 30; ++i) {
    dds::ReceivedPose r;
    REQUIRE(sub.take(r, 5s));
    const auto o = stats.observe(r.pose, r.receive_realtime_ns);
    CHECK(o.stale);
    CHECK(o.age_us >= 500'000.0);
  }
  CHECK(stats.total().live == 0);
}

TEST_CASE("bikesimctl pose logic: --count N --json prints N live samples and a summary - done") {
  auto pub = start_testpub(113);
  expect_ready(pub);
  ctl::PoseCommandOptions options;
  options.participant = local(113);
  options.count = 60;
  options.json = true;
  options.timeout_s = 5.0;
  std::ostringstream out, err;
  CHECK(ctl::run_pose_command(options, out, err) == ctl::StreamEnd::kDone);
  std::istringstream lines(out.str());
  std::string line;
  int poses = 0;
  nlohmann::json summary;
  std::uint64_t previous = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "pose") {
      ++poses;
      CHECK(json_shape(j) == kPoseLine);
      CHECK(j["stale"] == false);
      const auto cycle = j["cycle"].get<std::uint64_t>();
      if (poses > 1) CHECK(cycle > previous);
      previous = cycle;
      CHECK(j["x_m"].get<double>() == dds::testing::synthetic_record(cycle).x_m);
    } else {
      summary = j;
    }
  }
  CHECK(poses == 60);
  CHECK(summary["type"] == "summary");
  CHECK(summary["live"] == 60);
  CHECK(json_shape(summary) == kSummaryLine);
  CHECK(err.str().empty());
}

TEST_CASE(
    "bikesimctl pose logic: --summary prints one line per second - stale samples are counted - not live") {
  auto pub = start_testpub(114, {"--stamp-offset-ms", "300"});
  expect_ready(pub);
  ctl::PoseCommandOptions options;
  options.participant = local(114);
  options.summary = true;
  options.json = true;
  options.max_age_ms = 100;
  std::atomic<bool> interrupted{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(2500ms);
    interrupted = true;
  });
  std::ostringstream out, err;
  const auto end = ctl::run_pose_command(options, out, err, &interrupted);
  stopper.join();
  CHECK(end == ctl::StreamEnd::kDone);
  std::istringstream lines(out.str());
  std::string line;
  int windows = 0;
  nlohmann::json summary;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "window") {
      ++windows;
      CHECK(json_shape(j) == kSummaryLine);
      CHECK(j["live"] == 0);
    }
    if (j["type"] == "summary") summary = j;
    CHECK(j["type"] != "pose");
  }
  CHECK(windows >= 1);
  CHECK(summary["stale"].get<int>() > 0);
  CHECK(summary["live"] == 0);
}

TEST_CASE("dds-status logic prints the status - pose and status time out when nobody publishes") {
  {
    auto pub = start_testpub(115);
    expect_ready(pub);
    ctl::StatusCommandOptions options;
    options.participant = local(115);
    options.json = true;
    std::ostringstream out, err;
    CHECK(ctl::run_status_command(options, out, err) == ctl::StreamEnd::kDone);
    const auto j = nlohmann::json::parse(out.str());
    CHECK(j["state_name"] == "RUNNING");
    CHECK(j["cycles"].get<std::uint64_t>() > 0);
    CHECK(json_shape(j) == kStatusLine);
  }
  ctl::PoseCommandOptions pose;
  pose.participant = local(116);  // nobody publishes here
  pose.count = 1;
  pose.timeout_s = 0.5;
  std::ostringstream out, err;
  CHECK(ctl::run_pose_command(pose, out, err) == ctl::StreamEnd::kTimedOut);
  CHECK(err.str().find("no sample") != std::string::npos);
  ctl::StatusCommandOptions status;
  status.participant = local(116);
  status.timeout_s = 0.5;
  std::ostringstream out2, err2;
  CHECK(ctl::run_status_command(status, out2, err2) == ctl::StreamEnd::kTimedOut);
}

TEST_CASE("a SIGKILLed publisher: the subscriber sees the stream stop - no crash") {
  auto pub = start_testpub(117);
  expect_ready(pub);
  dds::PoseSubscriber sub({.participant = local(117), .depth = 16});
  dds::ReceivedPose r;
  REQUIRE(sub.take(r, 5s));
  pub.signal(SIGKILL);
  CHECK(pub.wait() == 128 + SIGKILL);
  while (sub.take(r, 200ms)) {
  }  // drain what was in flight
  CHECK_FALSE(sub.take(r, 500ms));
  // Its /dev/shm/fastrtps_* segments are removed by netns-run once nothing maps them.
}

TEST_CASE("bikesimctl pose / dds-status logic: bad options throw, naming the command and the option") {
  ctl::PoseCommandOptions pose;
  pose.max_age_ms = 0.0;
  std::ostringstream out, err;
  CHECK_THROWS_WITH_AS(ctl::run_pose_command(pose, out, err),
                       doctest::Contains("bikesimctl pose: --max-age-ms"), std::runtime_error);
  ctl::StatusCommandOptions status;
  status.timeout_s = 0.0;
  CHECK_THROWS_WITH_AS(ctl::run_status_command(status, out, err),
                       doctest::Contains("bikesimctl dds-status: --timeout-s"), std::runtime_error);
  CHECK(out.str().empty());
}
