#pragma once
// What the server still has to send to one client. Bounded: when a client reads too slowly, its oldest data
// frames (messageData, time) are dropped and counted; control frames (serverInfo, advertise, status) are
// kept. Only that client loses anything: the others and the source never wait for it.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

namespace bikesim::bridge {

struct Frame {
  std::string bytes;  // LWS_PRE bytes of headroom, then the frame
  bool binary = false;
  bool droppable = true;  // data frames may be dropped, control frames not
};

class ClientQueue {
 public:
  explicit ClientQueue(std::size_t max_frames = 512) : max_frames_(max_frames) {}

  // False when the frame could not be queued (full of control frames: the client is not reading at all).
  bool push(Frame frame);
  [[nodiscard]] bool empty() const { return frames_.empty(); }
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  [[nodiscard]] Frame& front() { return frames_.front(); }
  void pop() {
    frames_.pop_front();
    ++sent_;
  }

  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }

 private:
  std::size_t max_frames_;
  std::deque<Frame> frames_;
  std::uint64_t dropped_ = 0;
  std::uint64_t sent_ = 0;
};

}  // namespace bikesim::bridge
