#pragma once
// Readers of bikesim/pose and bikesim/status (for bikesimctl, tests and the benchmark). Not for the RT thread.
#include <chrono>
#include <cstdint>

#include "bikesim/dds/participant.hpp"

namespace eprosima::fastdds::dds {
class Subscriber;
class Topic;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace bikesim::dds {

struct ReceivedPose {
  Pose pose;
  std::uint64_t receive_realtime_ns = 0;  // CLOCK_REALTIME right after take()
  // The RTPS sequence number the writer gave the sample (1, 2, 3, ... per DataWriter, one per write()): a gap
  // between two samples of one writer is a sample lost between writer and reader, whatever the publish rate.
  std::uint64_t sequence_number = 0;
};

struct PoseSubscriberOptions {
  ParticipantOptions participant;
  // Reader history (KEEP_LAST). Deeper than the writer's 1 so a briefly busy reader does not drop samples;
  // after a stall the backlog arrives old and is reported stale.
  std::int32_t depth = 16;
};

// BEST_EFFORT, VOLATILE reader of bikesim/pose.
class PoseSubscriber {
 public:
  explicit PoseSubscriber(const PoseSubscriberOptions& options);  // throws std::runtime_error
  ~PoseSubscriber();
  PoseSubscriber(const PoseSubscriber&) = delete;
  PoseSubscriber& operator=(const PoseSubscriber&) = delete;

  // Takes the next sample, waiting up to `timeout`; false on timeout.
  [[nodiscard]] bool take(ReceivedPose& out, std::chrono::nanoseconds timeout);
  // Number of matched publishers (writers) right now.
  [[nodiscard]] int matched_publishers() const;

 private:
  Participant participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// RELIABLE + TRANSIENT_LOCAL depth 1 reader of bikesim/status: a late joiner gets the last status at once.
class StatusSubscriber {
 public:
  explicit StatusSubscriber(const ParticipantOptions& options);  // throws std::runtime_error
  ~StatusSubscriber();
  StatusSubscriber(const StatusSubscriber&) = delete;
  StatusSubscriber& operator=(const StatusSubscriber&) = delete;

  [[nodiscard]] bool take(Status& out, std::chrono::nanoseconds timeout);
  [[nodiscard]] int matched_publishers() const;

 private:
  Participant participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace bikesim::dds
