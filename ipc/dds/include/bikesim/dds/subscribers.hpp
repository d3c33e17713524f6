#pragma once
// Readers of bikesim/pose and bikesim/status (for bikesimctl, tests and the benchmark). Not for the RT
// thread.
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

// A reader of one topic on its own participant: Sample is what take() fills, Options what it is made from
// (the topic's QoS is in subscribers.cpp). Instantiated for the two aliases below only.
template <typename Sample, typename Options>
class TopicSubscriber {
 public:
  // Owns only its participant, whose destructor deletes the subscriber, topic and reader with it
  // (delete_contained_entities); neither copyable nor movable, as the participant.
  explicit TopicSubscriber(const Options& options);  // throws std::runtime_error

  // Takes the next sample, waiting up to `timeout`; false on timeout.
  [[nodiscard]] bool take(Sample& out, std::chrono::nanoseconds timeout);
  // Number of matched publishers (writers) right now.
  [[nodiscard]] int matched_publishers() const;

 private:
  Participant participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// BEST_EFFORT, VOLATILE reader of bikesim/pose.
using PoseSubscriber = TopicSubscriber<ReceivedPose, PoseSubscriberOptions>;
// RELIABLE + TRANSIENT_LOCAL depth 1 reader of bikesim/status: a late joiner gets the last status at once.
using StatusSubscriber = TopicSubscriber<Status, ParticipantOptions>;

extern template class TopicSubscriber<ReceivedPose, PoseSubscriberOptions>;
extern template class TopicSubscriber<Status, ParticipantOptions>;

}  // namespace bikesim::dds
