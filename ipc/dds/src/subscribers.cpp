#include "bikesim/dds/subscribers.hpp"

#include <time.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

namespace bikesim::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds t) {
  if (t.count() < 0) t = std::chrono::nanoseconds(0);
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(t);
  return {static_cast<std::int32_t>(s.count()), static_cast<std::uint32_t>((t - s).count())};
}

struct ReaderParts {
  fdds::Subscriber* subscriber;
  fdds::Topic* topic;
  fdds::DataReader* reader;
};

ReaderParts make_reader(fdds::DomainParticipant& dp, const char* topic_name, const char* type_name,
                        const fdds::DataReaderQos& qos) {
  auto* subscriber = dp.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber == nullptr) throw std::runtime_error("DDS subscriber could not be created");
  auto* topic = dp.create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr)
    throw std::runtime_error(std::string("DDS topic ") + topic_name + " could not be created");
  auto* reader = subscriber->create_datareader(topic, qos);
  if (reader == nullptr)
    throw std::runtime_error(std::string("DDS reader of ") + topic_name + " could not be created");
  return {subscriber, topic, reader};
}

template <typename T>
bool take_one(fdds::DataReader* reader, T& out, std::chrono::nanoseconds timeout,
              std::uint64_t* sequence = nullptr) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // skip disposal/unregister notifications
      if (sequence != nullptr) *sequence = info.sample_identity.sequence_number().to64long();
      return true;
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) return false;
    (void)reader->wait_for_unread_message(
        to_duration(std::chrono::duration_cast<std::chrono::nanoseconds>(left)));
  }
}

int matched(fdds::DataReader* reader) {
  fdds::SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return status.current_count;
}

// Per topic: the participant's options, the reader's QoS, the topic and type names.
const ParticipantOptions& participant_of(const PoseSubscriberOptions& o) { return o.participant; }
const ParticipantOptions& participant_of(const ParticipantOptions& o) { return o; }

ReaderParts make_topic_reader(fdds::DomainParticipant& dp, const PoseSubscriberOptions& options) {
  if (options.depth < 1) throw std::invalid_argument("PoseSubscriber: depth must be >= 1");
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = options.depth;
  // KEEP_LAST `depth` per instance: one instance per rig_id (the key), so a busy rig never evicts another's
  // samples.
  q.resource_limits().max_samples = options.depth * kMaxRigs;
  q.resource_limits().max_instances = kMaxRigs;
  q.resource_limits().max_samples_per_instance = options.depth;
  q.resource_limits().allocated_samples = options.depth;
  return make_reader(dp, kPoseTopic, "bikesim::Pose", q);
}

ReaderParts make_topic_reader(fdds::DomainParticipant& dp, const ParticipantOptions& /*status*/) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;  // per instance: the last status of every rig
  q.resource_limits().max_samples = kMaxRigs;
  q.resource_limits().max_instances = kMaxRigs;
  q.resource_limits().max_samples_per_instance = 1;
  return make_reader(dp, kStatusTopic, "bikesim::Status", q);
}

bool take_sample(fdds::DataReader* reader, ReceivedPose& out, std::chrono::nanoseconds timeout) {
  if (!take_one(reader, out.pose, timeout, &out.sequence_number)) return false;
  out.receive_realtime_ns = realtime_ns();
  return true;
}

bool take_sample(fdds::DataReader* reader, Status& out, std::chrono::nanoseconds timeout) {
  return take_one(reader, out, timeout);
}

}  // namespace

template <typename Sample, typename Options>
TopicSubscriber<Sample, Options>::TopicSubscriber(const Options& options)
    : participant_(participant_of(options)) {
  const ReaderParts parts = make_topic_reader(participant_.get(), options);
  subscriber_ = parts.subscriber;
  topic_ = parts.topic;
  reader_ = parts.reader;
}

template <typename Sample, typename Options>
bool TopicSubscriber<Sample, Options>::take(Sample& out, std::chrono::nanoseconds timeout) {
  return take_sample(reader_, out, timeout);
}

template <typename Sample, typename Options>
int TopicSubscriber<Sample, Options>::matched_publishers() const {
  return matched(reader_);
}

template class TopicSubscriber<ReceivedPose, PoseSubscriberOptions>;
template class TopicSubscriber<Status, ParticipantOptions>;

}  // namespace bikesim::dds
