// WsServer's per-client protocol work: client ops, fan-out of samples, time messages, slow-client handling.
#include <libwebsockets.h>

#include "bikesim/ipc/clock.hpp"
#include "channels.hpp"
#include "ws_server.hpp"

namespace bikesim::bridge {
namespace {

constexpr std::uint64_t kDropReportPeriodNs = 1'000'000'000ull;

}  // namespace

void WsServer::queue_text(ClientState& c, const std::string& text, bool droppable) {
  Frame f;
  f.bytes.assign(LWS_PRE, '\0');
  f.bytes += text;
  f.binary = false;
  f.droppable = droppable;
  if (!c.queue.push(std::move(f))) {
    // Hundreds of control messages unread: the client is not reading at all.
    lws_set_timeout(c.wsi, PENDING_TIMEOUT_USER_OK, LWS_TO_KILL_ASYNC);
    return;
  }
  lws_callback_on_writable(c.wsi);
}

void WsServer::queue_status(ClientState& c, StatusLevel level, const std::string& message) {
  queue_text(c, status_json(level, message));
}

void WsServer::handle_text(ClientState& c, const std::string& text) {
  const ClientOp op = parse_client_text(text);
  switch (op.kind) {
    case ClientOp::Kind::kSubscribe: handle_subscribe(c, op); break;
    case ClientOp::Kind::kUnsubscribe: handle_unsubscribe(c, op); break;
    case ClientOp::Kind::kUnsupported:
    case ClientOp::Kind::kError: queue_status(c, StatusLevel::kError, op.error); break;
  }
}

void WsServer::handle_subscribe(ClientState& c, const ClientOp& op) {
  for (const auto& s : op.subscriptions) {
    bool known = false;
    for (const auto& ch : channels_) known = known || ch.id == s.channel_id;
    if (!known) {
      std::string ids;
      for (const auto& ch : channels_)
        ids += (ids.empty() ? "" : ", ") + std::to_string(ch.id) + " " + ch.topic;
      queue_status(
          c, StatusLevel::kError,
          "subscribe: no channel with id " + std::to_string(s.channel_id) + " (advertised: " + ids + ")");
      continue;
    }
    if (c.channel_of_subscription.count(s.id) != 0) {
      queue_status(c, StatusLevel::kError,
                   "subscribe: subscription id " + std::to_string(s.id) + " is in use");
      continue;
    }
    bool already = false;
    for (const auto& [id, channel] : c.channel_of_subscription) already = already || channel == s.channel_id;
    if (already) {
      queue_status(c, StatusLevel::kError,
                   "subscribe: already subscribed to channel " + std::to_string(s.channel_id) +
                       " (one subscription per channel)");
      continue;
    }
    c.channel_of_subscription[s.id] = s.channel_id;
  }
}

void WsServer::handle_unsubscribe(ClientState& c, const ClientOp& op) {
  for (const auto id : op.subscription_ids) {
    if (c.channel_of_subscription.erase(id) == 0) {
      queue_status(c, StatusLevel::kWarning, "unsubscribe: no subscription with id " + std::to_string(id));
    }
  }
}

void WsServer::dispatch(const Sample& sample) {
  const auto channel = static_cast<std::uint32_t>(sample.channel);
  for (auto& [wsi, client] : clients_) {
    ClientState& c = *client;
    if (c.closing) continue;
    for (const auto& [sub_id, sub_channel] : c.channel_of_subscription) {
      if (sub_channel != channel) continue;
      Frame f;
      f.binary = true;
      f.droppable = true;
      f.bytes = sample.channel == ChannelId::kStatus
                    ? message_data_frame(
                          sub_id, sample.stamp_ns,
                          add_link_fields(sample.payload, c.queue.dropped(), c.queue.sent(), clients_.size()),
                          LWS_PRE)
                    : message_data_frame(sub_id, sample.stamp_ns, sample.payload, LWS_PRE);
      c.queue.push(std::move(f));
      lws_callback_on_writable(wsi);
    }
  }
}

void WsServer::tick(std::uint64_t now_ns) {
  const auto stall_ns = static_cast<std::uint64_t>(options_.stall_timeout_s * 1e9);
  const bool send_time = now_ns >= next_time_ns_;
  if (send_time) next_time_ns_ = now_ns + static_cast<std::uint64_t>(1e9 / options_.time_rate_hz);
  const std::uint64_t stamp = ipc::realtime_ns();
  for (auto& [wsi, client] : clients_) {
    ClientState& c = *client;
    if (!c.queue.empty() && now_ns - c.last_progress_ns > stall_ns) {
      // Takes nothing at all: close it (asynchronously; the CLOSED callback removes it).
      lws_set_timeout(wsi, PENDING_TIMEOUT_USER_OK, LWS_TO_KILL_ASYNC);
      continue;
    }
    if (c.closing) continue;
    if (send_time) {
      Frame f;
      f.binary = true;
      f.bytes = time_frame(stamp, LWS_PRE);
      c.queue.push(std::move(f));
      lws_callback_on_writable(wsi);
    }
    if (c.queue.dropped() > c.dropped_reported && now_ns - c.last_drop_report_ns >= kDropReportPeriodNs) {
      queue_status(c, StatusLevel::kWarning,
                   "this client reads too slowly: " + std::to_string(c.queue.dropped() - c.dropped_reported) +
                       " messages dropped for it (" + std::to_string(c.queue.dropped()) +
                       " since it connected)");
      c.dropped_reported = c.queue.dropped();
      c.last_drop_report_ns = now_ns;
    }
  }
}

}  // namespace bikesim::bridge
