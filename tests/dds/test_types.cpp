// The fastddsgen-generated types (built from ipc/dds/idl at build time) and the record -> sample mapping.
#include <doctest/doctest.h>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <vector>

#include "bikesim/core/run_state.hpp"
#include "bikesim/dds/latency_percentiles.hpp"
#include "bikesim/dds/pose_mapping.hpp"
#include "bikesim/dds/types.hpp"

using namespace bikesim;

namespace {

Pose sample_pose() {
  Pose p;
  p.rig_id("rig-7");
  p.stamp_ns(1'765'000'000'123'456'789ULL);
  p.cycle(123456789012ULL);
  p.x_m(12.5);
  p.y_m(-3.25);
  p.pitch_rad(0.3141);
  p.yaw_rad(-1.5);
  p.roll_rad(0.07);
  p.steer_rad(-0.02);
  p.rear_wheel_angle_rad(6.0);
  p.speed_mps(4.6);
  return p;
}

Status sample_status() {
  Status s;
  s.rig_id("rig-7");
  s.stamp_ns(42);
  s.state(static_cast<std::uint8_t>(core::RunState::kFault));
  s.state_name("FAULT");
  s.fault_code(0x8611);
  s.fault_text("drive: following error");
  s.speed_mps(3.5);
  s.cycles(1'000'000);
  s.overruns(3);
  s.wake_latency_p50_us(7);
  s.wake_latency_p99_us(35);
  s.wake_latency_max_us(120.5);
  s.uptime_s(1000.25);
  return s;
}

template <typename T>
T cdr_round_trip(const T& in) {
  std::vector<char> bytes(4 + T::getMaxCdrSerializedSize());  // + encapsulation header
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr writer(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                eprosima::fastcdr::Cdr::DDS_CDR);
  writer.serialize_encapsulation();
  in.serialize(writer);
  CHECK(writer.getSerializedDataLength() > 0);
  eprosima::fastcdr::FastBuffer read_buffer(bytes.data(), writer.getSerializedDataLength());
  eprosima::fastcdr::Cdr reader(read_buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                eprosima::fastcdr::Cdr::DDS_CDR);
  reader.read_encapsulation();
  T out;
  out.deserialize(reader);
  return out;
}

}  // namespace

TEST_CASE("Pose survives a Fast CDR round trip - and the PubSubType's payload round trip") {
  const Pose in = sample_pose();
  CHECK(cdr_round_trip(in) == in);

  PosePubSubType type;
  CHECK(std::string(type.getName()) == "bikesim::Pose");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  Pose copy_in = in;
  REQUIRE(type.serialize(&copy_in, &payload));
  // encapsulation + rig_id (4-byte length, "rig-7\0", padded to 8 for the uint64s) + 2 uint64 + 8 doubles
  CHECK(payload.length == 4 + 16 + 2 * 8 + 8 * 8);
  Pose out;
  REQUIRE(type.deserialize(&payload, &out));
  CHECK(out == in);
  CHECK(out.rig_id().to_string() == "rig-7");
  CHECK(out.cycle() == 123456789012ULL);
  CHECK(out.speed_mps() == doctest::Approx(4.6));
}

TEST_CASE("rig_id is the DDS key of Pose and Status: one instance per rig, whatever the other fields") {
  PosePubSubType pose_type;
  StatusPubSubType status_type;
  CHECK(pose_type.m_isGetKeyDefined);
  CHECK(status_type.m_isGetKeyDefined);
  const auto key_of = [&](auto& type, auto sample) {
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    REQUIRE(type.getKey(&sample, &handle, false));
    return handle;
  };
  Pose a = sample_pose(), a_later = sample_pose(), b = sample_pose();
  a_later.cycle(a.cycle() + 8);
  a_later.roll_rad(0.3);
  b.rig_id("rig-8");
  CHECK(key_of(pose_type, a) == key_of(pose_type, a_later));
  CHECK(key_of(pose_type, a) != key_of(pose_type, b));
  Status s = sample_status(), t = sample_status();
  t.rig_id("rig-8");
  CHECK(key_of(status_type, s) != key_of(status_type, t));
}

TEST_CASE("Status survives a round trip - bounded strings included") {
  const Status in = sample_status();
  const Status out = cdr_round_trip(in);
  CHECK(out == in);
  CHECK(out.fault_text().to_string() == "drive: following error");
  CHECK(out.state_name().to_string() == "FAULT");

  StatusPubSubType type;
  CHECK(std::string(type.getName()) == "bikesim::Status");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  Status copy_in = in;
  REQUIRE(type.serialize(&copy_in, &payload));
  Status out2;
  REQUIRE(type.deserialize(&payload, &out2));
  CHECK(out2 == in);
}

TEST_CASE("pose_from_record maps each CycleRecord field to the IDL field of the same meaning") {
  core::CycleRecord r{};
  r.stamp_ns = 99;
  r.cycle = 7;
  r.x_m = 1.0;
  r.y_m = 2.0;
  r.pitch_rad = 123.0;  // ignored: the pitch is an argument
  r.psi_rad = 0.3;
  r.phi_rad = 0.4;
  r.delta_rad = 0.5;
  r.rear_wheel_angle_rad = 0.6;
  r.v_mps = 4.0;
  const Pose p = dds::pose_from_record(r, 0.31);
  CHECK(p.stamp_ns() == 99);
  CHECK(p.cycle() == 7);
  CHECK(p.x_m() == 1.0);
  CHECK(p.y_m() == 2.0);
  CHECK(p.pitch_rad() == 0.31);
  CHECK(p.yaw_rad() == 0.3);
  CHECK(p.roll_rad() == 0.4);
  CHECK(p.steer_rad() == 0.5);
  CHECK(p.rear_wheel_angle_rad() == 0.6);
  CHECK(p.speed_mps() == 4.0);
}

TEST_CASE("status_from: state - fault - counters - latency percentiles from the 1 us histogram - uptime") {
  core::CycleRecord r{};
  r.state = static_cast<std::uint64_t>(core::RunState::kRunning);
  r.v_mps = 5.0;
  r.cycle = 999;
  r.t_s = 0.999;
  r.fault_code = 0;
  core::LoopCounters c{};
  c.cycles = 1000;
  c.overruns = 2;
  c.max_latency_ns = 250'000;
  c.start_realtime_ns = 1'000'000'000;
  c.latency_histogram_us[5] = 900;   // 900 samples in [5, 6) us
  c.latency_histogram_us[40] = 100;  // 100 samples in [40, 41) us

  const auto s = dds::status_from(&r, &c, "", 3'500'000'000ULL);
  CHECK(s.state() == static_cast<std::uint8_t>(core::RunState::kRunning));
  CHECK(s.state_name().to_string() == "RUNNING");
  CHECK(s.speed_mps() == 5.0);
  CHECK(s.cycles() == 1000);
  CHECK(s.overruns() == 2);
  CHECK(s.wake_latency_p50_us() == 6.0);  // upper edge of the bin holding the median
  CHECK(s.wake_latency_p99_us() == 41.0);
  CHECK(s.wake_latency_max_us() == 250.0);
  CHECK(s.uptime_s() == doctest::Approx(2.5));

  SUBCASE("without counters the record's values are used and percentiles are unknown") {
    const auto t = dds::status_from(&r, nullptr, "", 3'500'000'000ULL);
    CHECK(t.cycles() == 1000);
    CHECK(t.uptime_s() == doctest::Approx(0.999));
    CHECK(std::isnan(t.wake_latency_p50_us()));
    CHECK(std::isnan(t.wake_latency_max_us()));
  }
  SUBCASE("a fault text longer than the IDL bound (128) is cut, not rejected") {
    r.fault_code = 5;
    const auto t = dds::status_from(&r, &c, std::string(300, 'x'), 0);
    CHECK(t.fault_code() == 5);
    CHECK(t.fault_text().size() == 128);
  }
  SUBCASE("an out-of-range state value is sent as INIT, not as garbage") {
    r.state = 200;
    CHECK(dds::status_from(&r, &c, "", 0).state_name().to_string() == "INIT");
  }
  SUBCASE("no record yet") {
    const auto t = dds::status_from(nullptr, nullptr, "", 0);
    CHECK(t.state_name().to_string() == "INIT");
    CHECK(t.cycles() == 0);
  }
}

TEST_CASE("percentiles: nearest rank") {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const auto p = dds::percentiles(v);
  CHECK(p.count == 100);
  CHECK(p.p50 == 50.0);
  CHECK(p.p99 == 99.0);
  CHECK(p.max == 100.0);
  std::vector<double> empty;
  CHECK(dds::percentiles(empty).count == 0);
  core::LoopCounters none{};
  CHECK(std::isnan(dds::histogram_percentile_us(none, 0.5)));
}
