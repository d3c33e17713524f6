#pragma once
// The bridge's server on one port (libwebsockets): the Foxglove WebSocket protocol v1 for clients that ask
// for the subprotocol "foxglove.websocket.v1", and the viewer's static files over HTTP for everything else.
// Runs on the calling thread (run()); the sources hand samples over through the Hub.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "client_queue.hpp"
#include "foxglove_protocol.hpp"
#include "hub.hpp"

struct lws;
struct lws_context;

namespace bikesim::bridge {

struct ServerOptions {
  std::string address = "127.0.0.1";  // "0.0.0.0" listens on every interface
  int port = 8765;                    // 0: any free port (see port())
  std::string web_root;               // folder with index.html; empty: no HTTP files (404)
  std::size_t max_clients = 8;
  std::size_t client_queue_frames = 512;
  double stall_timeout_s = 10.0;  // a client that has taken nothing for this long with data waiting is closed
  double time_rate_hz = 10.0;     // `time` messages
  std::string name = "bikesim-bridge";
  nlohmann::json metadata = nlohmann::json::object();  // serverInfo metadata (string values)
  bool with_cycle = true;
};

struct ClientState {
  lws* wsi = nullptr;
  ClientQueue queue;
  std::map<std::uint32_t, std::uint32_t> channel_of_subscription;
  std::string rx;
  bool rx_binary = false;
  bool closing = false;  // close once the queue is sent (rejected client, protocol violation)
  std::uint64_t last_progress_ns = 0;
  std::uint64_t dropped_reported = 0;
  std::uint64_t last_drop_report_ns = 0;
  std::string peer;
  explicit ClientState(std::size_t frames) : queue(frames) {}
};

class WsServer {
 public:
  WsServer(ServerOptions options, Hub& hub);  // throws std::runtime_error (port in use, bad address)
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  [[nodiscard]] int port() const { return port_; }
  // Serves until `stop` is true (checked after each wake-up; call wake() after setting it).
  void run(const std::atomic<bool>& stop);
  // Thread-safe: makes run() look at the hub and the timers now.
  void wake();
  // Thread-safe: ask for the periodic work (time messages, slow-client checks) on the next wake-up.
  void request_tick() { tick_requested_.store(true); }

  // libwebsockets' callback lands here (reason: enum lws_callback_reasons).
  int on_event(lws* wsi, int reason, void* user, void* in, std::size_t len);

 private:
  int on_established(lws* wsi);
  int on_receive(lws* wsi, const void* in, std::size_t len);
  int on_writeable(lws* wsi);
  void on_wake();
  void handle_text(ClientState& c, const std::string& text);
  void handle_subscribe(ClientState& c, const ClientOp& op);
  void handle_unsubscribe(ClientState& c, const ClientOp& op);
  void dispatch(const Sample& sample);
  void tick(std::uint64_t now_ns);
  void queue_text(ClientState& c, const std::string& text, bool droppable = false);
  void queue_status(ClientState& c, StatusLevel level, const std::string& message);

  ServerOptions options_;
  Hub& hub_;
  std::vector<ChannelInfo> channels_;
  std::string server_info_;
  std::string advertise_;
  lws_context* context_ = nullptr;
  int port_ = 0;
  std::unordered_map<lws*, std::unique_ptr<ClientState>> clients_;
  std::deque<Sample> batch_;
  std::atomic<bool> tick_requested_{false};
  std::uint64_t next_time_ns_ = 0;
  struct Mount;
  std::unique_ptr<Mount> mount_;
};

}  // namespace bikesim::bridge
