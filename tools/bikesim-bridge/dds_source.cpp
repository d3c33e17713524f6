#include <chrono>
#include <thread>

#include "bikesim/dds/subscribers.hpp"
#include "sources.hpp"

namespace bikesim::bridge {
namespace {
constexpr auto kSlice = std::chrono::milliseconds(100);  // wake-up granularity for stop

// The sample's own rig id (its DDS key), else the bridge's --rig-id (a publisher that leaves the key empty).
template <typename Sample>
std::string rig_of(const Sample& s, const std::string& fallback) {
  std::string id = dds::rig_id_of(s);
  return id.empty() ? fallback : id;
}
}  // namespace

struct DdsSource::Impl {
  DdsSourceOptions options;
  Hub& hub;
  dds::PoseSubscriber poses;
  dds::StatusSubscriber statuses;
  Impl(const DdsSourceOptions& o, Hub& h)
      : options(o), hub(h), poses(dds::PoseSubscriberOptions{o.participant, 16}), statuses(o.participant) {}
};

DdsSource::DdsSource(const DdsSourceOptions& options, Hub& hub) : impl_(new Impl(options, hub)) {}

DdsSource::~DdsSource() { delete impl_; }

void DdsSource::run(const std::atomic<bool>& stop) {
  std::thread status_thread([this, &stop] {
    bikesim::Status s;
    while (!stop.load()) {
      if (impl_->statuses.take(s, kSlice)) {
        impl_->hub.push(
            {ChannelId::kStatus, s.stamp_ns(), status_payload(rig_of(s, impl_->options.rig_id), s, "dds")});
      }
    }
  });
  dds::ReceivedPose r;
  while (!stop.load()) {
    if (impl_->poses.take(r, kSlice)) {
      impl_->hub.push(
          {ChannelId::kPose, r.pose.stamp_ns(), pose_payload(rig_of(r.pose, impl_->options.rig_id), r.pose)});
    }
  }
  status_thread.join();
}

}  // namespace bikesim::bridge
