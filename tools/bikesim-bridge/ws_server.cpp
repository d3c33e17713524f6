#include "ws_server.hpp"

#include <libwebsockets.h>

#include <stdexcept>

#include "bikesim/ipc/clock.hpp"
#include "channels.hpp"

namespace bikesim::bridge {
namespace {

constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;

int lws_entry(lws* wsi, lws_callback_reasons reason, void* user, void* in, std::size_t len) {
  auto* server = static_cast<WsServer*>(lws_context_user(lws_get_context(wsi)));
  if (server == nullptr) return lws_callback_http_dummy(wsi, reason, user, in, len);
  return server->on_event(wsi, static_cast<int>(reason), user, in, len);
}

// protocols[0] serves both: WebSocket connections that asked for foxglove.websocket.v1, and plain HTTP
// (files).
const lws_protocols kProtocols[] = {
    {kSubprotocol, lws_entry, 0, 4096, 0, nullptr, 0},
    {nullptr, nullptr, 0, 0, 0, nullptr, 0},
};

bool offers_subprotocol(lws* wsi) {
  char header[256] = {};
  const int n = lws_hdr_copy(wsi, header, sizeof header, WSI_TOKEN_PROTOCOL);
  if (n <= 0) return false;
  const std::string_view offered(header, static_cast<std::size_t>(n));
  return offered.find(kSubprotocol) != std::string_view::npos;
}

}  // namespace

struct WsServer::Mount {
  lws_http_mount mount{};
  std::string origin;
};

WsServer::WsServer(ServerOptions options, Hub& hub)
    : options_(std::move(options)), hub_(hub), channels_(channel_table(options_.with_cycle)) {
  server_info_ = server_info_json(options_.name, options_.metadata, std::to_string(ipc::realtime_ns()));
  advertise_ = advertise_json(channels_);
  lws_set_log_level(LLL_ERR | LLL_WARN, nullptr);

  lws_context_creation_info info{};
  info.port = options_.port;
  info.iface = options_.address == "0.0.0.0" ? nullptr : options_.address.c_str();
  info.protocols = kProtocols;
  info.user = this;
  info.gid = static_cast<gid_t>(-1);
  info.uid = static_cast<uid_t>(-1);
  info.options = LWS_SERVER_OPTION_VALIDATE_UTF8 | LWS_SERVER_OPTION_DISABLE_IPV6;
  if (!options_.web_root.empty()) {
    mount_ = std::make_unique<Mount>();
    mount_->origin = options_.web_root;
    mount_->mount.mountpoint = "/";
    mount_->mount.mountpoint_len = 1;
    mount_->mount.origin = mount_->origin.c_str();
    mount_->mount.def = "index.html";
    mount_->mount.origin_protocol = LWSMPRO_FILE;
    info.mounts = &mount_->mount;
  }
  context_ = lws_create_context(&info);
  if (context_ == nullptr) {
    throw std::runtime_error("cannot listen on " + options_.address + ":" + std::to_string(options_.port) +
                             " (address in use, or not an address of this host)");
  }
  port_ = lws_get_vhost_listen_port(lws_get_vhost_by_name(context_, "default"));
}

WsServer::~WsServer() {
  if (context_ != nullptr) lws_context_destroy(context_);
}

void WsServer::run(const std::atomic<bool>& stop) {
  while (!stop.load()) {
    if (lws_service(context_, 0) < 0) break;
  }
}

void WsServer::wake() { lws_cancel_service(context_); }

int WsServer::on_event(lws* wsi, int reason_int, void* user, void* in, std::size_t len) {
  const auto reason = static_cast<lws_callback_reasons>(reason_int);
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION:
      return offers_subprotocol(wsi) ? 0 : 1;  // nonzero: refuse the handshake
    case LWS_CALLBACK_ESTABLISHED: return on_established(wsi);
    case LWS_CALLBACK_RECEIVE: return on_receive(wsi, in, len);
    case LWS_CALLBACK_SERVER_WRITEABLE: return on_writeable(wsi);
    case LWS_CALLBACK_CLOSED: clients_.erase(wsi); return 0;
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED: on_wake(); return 0;
    default: return lws_callback_http_dummy(wsi, reason, user, in, len);
  }
}

int WsServer::on_established(lws* wsi) {
  auto client = std::make_unique<ClientState>(options_.client_queue_frames);
  client->wsi = wsi;
  client->last_progress_ns = ipc::monotonic_ns();
  char peer[128] = {};
  lws_get_peer_simple(wsi, peer, sizeof peer);
  client->peer = peer;
  ClientState& c = *client;
  const bool over_limit = clients_.size() >= options_.max_clients;
  clients_.emplace(wsi, std::move(client));
  if (over_limit) {
    queue_status(c, StatusLevel::kError,
                 "too many clients: this bridge serves at most " + std::to_string(options_.max_clients) +
                     " (bikesim-bridge --max-clients); closing");
    c.closing = true;
    return 0;
  }
  queue_text(c, server_info_);
  queue_text(c, advertise_);
  return 0;
}

int WsServer::on_receive(lws* wsi, const void* in, std::size_t len) {
  const auto it = clients_.find(wsi);
  if (it == clients_.end()) return -1;
  ClientState& c = *it->second;
  if (c.closing) return 0;
  if (c.rx.empty()) c.rx_binary = lws_frame_is_binary(wsi) != 0;
  if (c.rx.size() + len > kMaxClientMessageBytes) {
    queue_status(c, StatusLevel::kError,
                 "message larger than " + std::to_string(kMaxClientMessageBytes) + " bytes; closing");
    c.closing = true;
    c.rx.clear();
    return 0;
  }
  c.rx.append(static_cast<const char*>(in), len);
  if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi) != 0) return 0;
  std::string message;
  message.swap(c.rx);
  if (c.rx_binary) {
    queue_status(
        c, StatusLevel::kError,
        "binary client messages (clientPublish, service calls) are not supported: this bridge is read-only");
  } else {
    handle_text(c, message);
  }
  return 0;
}

int WsServer::on_writeable(lws* wsi) {
  const auto it = clients_.find(wsi);
  if (it == clients_.end()) return -1;
  ClientState& c = *it->second;
  while (!c.queue.empty() && !lws_send_pipe_choked(wsi)) {
    Frame& f = c.queue.front();
    const std::size_t n = f.bytes.size() - LWS_PRE;
    auto* data = reinterpret_cast<unsigned char*>(f.bytes.data()) + LWS_PRE;
    if (lws_write(wsi, data, n, f.binary ? LWS_WRITE_BINARY : LWS_WRITE_TEXT) < static_cast<int>(n))
      return -1;
    c.queue.pop();
    c.last_progress_ns = ipc::monotonic_ns();
  }
  if (!c.queue.empty()) {
    lws_callback_on_writable(wsi);
    return 0;
  }
  c.last_progress_ns = ipc::monotonic_ns();
  if (c.closing) {
    static const char kReason[] = "closed by bikesim-bridge";
    lws_close_reason(wsi, LWS_CLOSE_STATUS_POLICY_VIOLATION,
                     reinterpret_cast<unsigned char*>(const_cast<char*>(kReason)), sizeof kReason - 1);
    return -1;
  }
  return 0;
}

void WsServer::on_wake() {
  hub_.drain(batch_);
  for (const auto& sample : batch_) dispatch(sample);
  batch_.clear();
  if (tick_requested_.exchange(false)) tick(ipc::monotonic_ns());
}

}  // namespace bikesim::bridge
