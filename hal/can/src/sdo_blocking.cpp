#include "bikesim/can/sdo_blocking.hpp"

namespace bikesim::can {
namespace {
SdoStatus run(SdoClient& client, CanBus& bus, Clock& clock, const SdoBlockingOptions& opt) {
  CanFrame f;
  while (true) {
    const std::uint64_t now = clock.now_ns();
    while (client.busy() && bus.receive(f)) {
      if (!client.on_frame(f, now) && opt.other) opt.other->on_frame(f, now);
    }
    if (client.poll(clock.now_ns()) != SdoStatus::kBusy) return client.status();
    clock.sleep_for_ns(opt.poll_interval_ns);
  }
}
}  // namespace

SdoStatus sdo_download_blocking(SdoClient& client, CanBus& bus, Clock& clock, std::uint16_t index,
                                std::uint8_t sub, const std::uint8_t* data, std::size_t size,
                                const SdoBlockingOptions& opt) {
  if (!client.start_download(index, sub, data, size, clock.now_ns(), opt.timeout_ns, opt.force_segmented)) {
    return client.busy() ? SdoStatus::kBusy : client.status();
  }
  return run(client, bus, clock, opt);
}

SdoStatus sdo_upload_blocking(SdoClient& client, CanBus& bus, Clock& clock, std::uint16_t index,
                              std::uint8_t sub, const SdoBlockingOptions& opt) {
  if (!client.start_upload(index, sub, clock.now_ns(), opt.timeout_ns)) {
    return client.busy() ? SdoStatus::kBusy : client.status();
  }
  return run(client, bus, clock, opt);
}

SdoStatus sdo_write_blocking(SdoClient& client, CanBus& bus, Clock& clock, std::uint16_t index,
                             std::uint8_t sub, std::uint32_t value, std::size_t size,
                             const SdoBlockingOptions& opt) {
  std::uint8_t b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<std::uint8_t>(value >> (8 * i));
  return sdo_download_blocking(client, bus, clock, index, sub, b, size > 4 ? 4 : size, opt);
}

}  // namespace bikesim::can
