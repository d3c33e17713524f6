#include "bikesim/ipc/ring_status.hpp"

#include "bikesim/ipc/clock.hpp"
#include "posix_util.hpp"

namespace bikesim::ipc {

nlohmann::json ring_status_json(const StateRingReader& reader) {
  core::CycleRecord latest;
  StatusContext ctx;
  ctx.has_sample = reader.latest(latest);
  ctx.generation = reader.generation();
  ctx.writer_pid = reader.writer_pid();
  ctx.heartbeat_age_ns = reader.heartbeat_age_ns();
  ctx.period_ns = reader.period_ns();
  ctx.now_realtime_ns = realtime_ns();
  ctx.published = reader.head();
  return status_json(latest, reader.counters(), ctx);
}

}  // namespace bikesim::ipc
