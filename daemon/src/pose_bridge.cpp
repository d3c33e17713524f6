#include "pose_bridge.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "bikesim/core/run_state.hpp"
#include "bikesim/dds/participant.hpp"
#include "bikesim/dds/pose_publisher.hpp"
#include "bikesim/ipc/state_ring_reader.hpp"

namespace bikesim::daemon {

struct PoseBridge::Impl {
  ipc::StateRingReader reader;
  std::unique_ptr<dds::PosePublisher> publisher;
  explicit Impl(ipc::StateRingReader r) : reader(std::move(r)) {}
};

PoseBridge::PoseBridge(const config::Config& cfg) {
  auto reader = ipc::StateRingReader::attach(cfg.ipc.ring_path);
  if (!reader) throw std::runtime_error("dds: cannot read the state ring: " + reader.error().message);
  impl_ = std::make_unique<Impl>(std::move(reader.value()));

  dds::PosePublisherOptions options;
  options.participant.domain_id = static_cast<std::uint32_t>(cfg.dds.domain_id);
  options.participant.profile_file =
      cfg.dds.profile_file.empty() ? dds::default_profile_file() : cfg.dds.profile_file;
  options.participant.profile_name = dds::participant_profile_of(options.participant.profile_file);
  // Only the lab profile may leave the host; every other profile is checked to stay on it.
  options.participant.confine_to_host = options.participant.profile_name != "bikesim_lab";
  options.pose_rate_hz = cfg.dds.pose_rate_hz;
  options.status_rate_hz = cfg.dds.status_rate_hz;
  options.rig_id = cfg.dds.rig_id;
  options.initial_pitch_guess_rad = cfg.parameters.lambda;
  Impl* impl = impl_.get();
  impl_->publisher = std::make_unique<dds::PosePublisher>(
      options, [impl](core::CycleRecord& out) { return impl->reader.latest(out); },
      [impl](core::LoopCounters& out) {
        out = impl->reader.counters();
        return true;
      },
      dds::PitchFunction{},
      [](std::uint64_t code) { return std::string(core::to_string(static_cast<core::FaultCode>(code))); });
  spdlog::info(
      "dds: publishing bikesim/pose at {} Hz and bikesim/status at {} Hz as rig_id \"{}\", domain {}, "
      "profile {} ({})",
      cfg.dds.pose_rate_hz, cfg.dds.status_rate_hz, cfg.dds.rig_id, cfg.dds.domain_id,
      options.participant.profile_name, options.participant.profile_file);
}

PoseBridge::~PoseBridge() { stop(); }
void PoseBridge::start() { impl_->publisher->start(); }
void PoseBridge::stop() {
  if (!impl_ || !impl_->publisher || !impl_->publisher->running()) return;
  impl_->publisher->stop();
  const dds::PosePublisherStats s = impl_->publisher->stats();
  spdlog::info(
      "dds: {} poses and {} statuses written, {} missed deadlines, {} write failures; write() p50 {:.1f} us, "
      "p99 {:.1f} us, max {:.1f} us",
      s.poses_written, s.statuses_written, s.missed_deadlines, s.write_failures, s.write_p50_us,
      s.write_p99_us, s.write_max_us);
}

}  // namespace bikesim::daemon
