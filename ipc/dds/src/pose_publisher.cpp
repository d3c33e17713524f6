#include "bikesim/dds/pose_publisher.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

#include "bikesim/dds/pose_mapping.hpp"

namespace bikesim::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {

std::uint64_t now_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

timespec to_timespec(std::uint64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000ULL);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000ULL);
  return ts;
}

// What both writers share: KEEP_LAST 1 and the SYNCHRONOUS publish mode (the asynchronous mode stalls write()
// for milliseconds in Fast DDS 2.9, measured on the build machine); they differ in reliability and
// durability.
fdds::DataWriterQos keep_last_one_writer_qos(const fdds::Publisher& publisher,
                                             fdds::ReliabilityQosPolicyKind reliability,
                                             fdds::DurabilityQosPolicyKind durability) {
  fdds::DataWriterQos q = publisher.get_default_datawriter_qos();
  q.reliability().kind = reliability;
  q.durability().kind = durability;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  return q;
}

// Pose: BEST_EFFORT, VOLATILE, KEEP_LAST 1 in a PREALLOCATED history of one sample.
fdds::DataWriterQos pose_writer_qos(const fdds::Publisher& publisher) {
  fdds::DataWriterQos q =
      keep_last_one_writer_qos(publisher, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS);
  q.resource_limits().max_samples = 1;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = 1;
  q.resource_limits().allocated_samples = 1;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  return q;
}

// Status: RELIABLE + TRANSIENT_LOCAL depth 1, so a late joiner (also RELIABLE) gets the last status at once.
fdds::DataWriterQos status_writer_qos(const fdds::Publisher& publisher) {
  return keep_last_one_writer_qos(publisher, fdds::RELIABLE_RELIABILITY_QOS,
                                  fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

// Pose write() durations, 0.1 us bins up to 10 ms (the last bin collects the rest).
class DurationHistogram {
 public:
  void add(std::uint64_t ns) {
    const auto bin = std::min<std::uint64_t>(ns / 100, kBins - 1);
    bins_[bin].fetch_add(1, std::memory_order_relaxed);
    auto prev = max_ns_.load(std::memory_order_relaxed);
    while (ns > prev && !max_ns_.compare_exchange_weak(prev, ns, std::memory_order_relaxed)) {
    }
  }
  [[nodiscard]] double percentile_us(double q) const {
    std::uint64_t total = 0;
    for (const auto& b : bins_) total += b.load(std::memory_order_relaxed);
    if (total == 0) return 0.0;
    const auto rank =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total))));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i].load(std::memory_order_relaxed);
      if (seen >= rank) return static_cast<double>(i + 1) * 0.1;
    }
    return static_cast<double>(kBins) * 0.1;
  }
  [[nodiscard]] double max_us() const {
    return static_cast<double>(max_ns_.load(std::memory_order_relaxed)) / 1e3;
  }

 private:
  static constexpr std::size_t kBins = 100'000;
  std::array<std::atomic<std::uint64_t>, kBins> bins_{};
  std::atomic<std::uint64_t> max_ns_{0};
};

}  // namespace

struct PosePublisher::Impl {
  SampleSource latest;
  CountersSource counters;
  PitchFunction pitch;
  FaultTextFunction fault_text;
  Participant participant;
  fdds::Publisher* publisher = nullptr;
  fdds::Topic* pose_topic = nullptr;
  fdds::Topic* status_topic = nullptr;
  fdds::DataWriter* pose_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  std::atomic<std::uint64_t> ticks{0}, poses{0}, statuses{0}, failures{0}, no_sample{0}, repeated{0},
      missed{0};
  DurationHistogram write_durations;

  Impl(const ParticipantOptions& options, SampleSource l, CountersSource c, PitchFunction p,
       FaultTextFunction f)
      : latest(std::move(l)),
        counters(std::move(c)),
        pitch(std::move(p)),
        fault_text(std::move(f)),
        participant(options) {
    auto& dp = participant.get();
    publisher = dp.create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (publisher == nullptr) throw std::runtime_error("DDS publisher could not be created");
    pose_topic = dp.create_topic(kPoseTopic, "bikesim::Pose", fdds::TOPIC_QOS_DEFAULT);
    status_topic = dp.create_topic(kStatusTopic, "bikesim::Status", fdds::TOPIC_QOS_DEFAULT);
    if (pose_topic == nullptr || status_topic == nullptr)
      throw std::runtime_error("DDS topics could not be created");
    pose_writer = publisher->create_datawriter(pose_topic, pose_writer_qos(*publisher));
    status_writer = publisher->create_datawriter(status_topic, status_writer_qos(*publisher));
    if (pose_writer == nullptr || status_writer == nullptr) {
      throw std::runtime_error("DDS data writers for bikesim/pose and bikesim/status could not be created");
    }
  }
  // ~Participant deletes the contained entities.
};

PosePublisher::PosePublisher(PosePublisherOptions options, SampleSource latest, CountersSource counters,
                             PitchFunction pitch, FaultTextFunction fault_text)
    : options_(std::move(options)) {
  if (!latest) throw std::invalid_argument("PosePublisher: the sample source must be set");
  if (!(options_.pose_rate_hz > 0.0 && options_.pose_rate_hz <= 1000.0)) {
    throw std::invalid_argument("PosePublisher: pose_rate_hz must be in (0, 1000], got " +
                                std::to_string(options_.pose_rate_hz));
  }
  if (!(options_.status_rate_hz > 0.0 && options_.status_rate_hz <= options_.pose_rate_hz)) {
    throw std::invalid_argument("PosePublisher: status_rate_hz must be in (0, pose_rate_hz], got " +
                                std::to_string(options_.status_rate_hz));
  }
  if (options_.rig_id.empty() || options_.rig_id.size() > 64) {
    throw std::invalid_argument("PosePublisher: rig_id must be 1..64 bytes, got " +
                                std::to_string(options_.rig_id.size()));
  }
  impl_ = std::make_unique<Impl>(options_.participant, std::move(latest), std::move(counters),
                                 std::move(pitch), std::move(fault_text));
}

PosePublisher::~PosePublisher() { stop(); }

void PosePublisher::start() {
  if (thread_.joinable()) return;
  stop_requested_.store(false);
  thread_ = std::thread([this] { run(); });
}

void PosePublisher::stop() {
  stop_requested_.store(true);
  if (thread_.joinable()) thread_.join();
}

PosePublisherStats PosePublisher::stats() const {
  PosePublisherStats s;
  s.ticks = impl_->ticks.load();
  s.poses_written = impl_->poses.load();
  s.statuses_written = impl_->statuses.load();
  s.write_failures = impl_->failures.load();
  s.no_sample_ticks = impl_->no_sample.load();
  s.repeated_sample_ticks = impl_->repeated.load();
  s.missed_deadlines = impl_->missed.load();
  s.write_p50_us = impl_->write_durations.percentile_us(0.50);
  s.write_p99_us = impl_->write_durations.percentile_us(0.99);
  s.write_max_us = impl_->write_durations.max_us();
  return s;
}

void PosePublisher::run() {
  // Normal priority even if started from a SCHED_FIFO thread by mistake (docs/design.md §9: non-RT thread).
  sched_param param{};
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  pthread_setname_np(pthread_self(), "bikesim-dds");

  auto& d = *impl_;
  const auto status_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(options_.pose_rate_hz / options_.status_rate_hz)));
  const double period_ns = 1e9 / options_.pose_rate_hz;
  const std::uint64_t start_ns = now_ns(CLOCK_MONOTONIC);
  std::uint64_t tick = 0;
  core::CycleRecord record{};
  bool have_record = false;
  std::uint64_t last_cycle = 0;
  bool have_pose = false;
  double pitch = options_.initial_pitch_guess_rad;
  core::LoopCounters counters{};

  while (!stop_requested_.load(std::memory_order_relaxed)) {
    // Absolute deadlines start + k * period: no drift, whatever each tick costs.
    ++tick;
    const auto deadline = start_ns + static_cast<std::uint64_t>(static_cast<double>(tick) * period_ns);
    const timespec ts = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    if (stop_requested_.load(std::memory_order_relaxed)) break;
    d.ticks.fetch_add(1, std::memory_order_relaxed);

    core::CycleRecord fresh{};
    if (d.latest(fresh)) {
      record = fresh;
      have_record = true;
      if (have_pose && record.cycle <= last_cycle) {
        d.repeated.fetch_add(1, std::memory_order_relaxed);
      } else {
        const bool compute = d.pitch && (options_.always_compute_pitch || !std::isfinite(record.pitch_rad));
        if (compute) {
          pitch = d.pitch(record.phi_rad, record.delta_rad, pitch);
        } else {
          pitch = record.pitch_rad;
        }
        Pose pose = pose_from_record(record, pitch);
        pose.rig_id(options_.rig_id);
        const auto t0 = now_ns(CLOCK_MONOTONIC);
        const bool ok = d.pose_writer->write(&pose);
        d.write_durations.add(now_ns(CLOCK_MONOTONIC) - t0);
        (ok ? d.poses : d.failures).fetch_add(1, std::memory_order_relaxed);
        last_cycle = record.cycle;
        have_pose = true;
      }
    } else {
      d.no_sample.fetch_add(1, std::memory_order_relaxed);
    }

    if (tick % status_every == 1 || status_every == 1) {
      const bool have_counters = d.counters && d.counters(counters);
      const std::string text = have_record && record.fault_code != 0 && d.fault_text
                                   ? d.fault_text(record.fault_code)
                                   : std::string();
      Status status = status_from(have_record ? &record : nullptr, have_counters ? &counters : nullptr, text,
                                  now_ns(CLOCK_REALTIME));
      status.rig_id(options_.rig_id);
      (d.status_writer->write(&status) ? d.statuses : d.failures).fetch_add(1, std::memory_order_relaxed);
    }

    // Woke more than a period late: skip the missed deadlines, keep the phase.
    const auto now = now_ns(CLOCK_MONOTONIC);
    const auto next = start_ns + static_cast<std::uint64_t>(static_cast<double>(tick + 1) * period_ns);
    if (now > next) {
      const auto behind = static_cast<std::uint64_t>(static_cast<double>(now - start_ns) / period_ns) - tick;
      tick += behind;
      d.missed.fetch_add(behind, std::memory_order_relaxed);
    }
  }
}

}  // namespace bikesim::dds
