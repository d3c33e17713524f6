#include "client_queue.hpp"

#include <algorithm>

namespace bikesim::bridge {

bool ClientQueue::push(Frame frame) {
  if (frames_.size() >= max_frames_) {
    // A frame leaves the queue only once lws_write() has taken it whole, so any queued data frame can go.
    const auto oldest =
        std::find_if(frames_.begin(), frames_.end(), [](const Frame& f) { return f.droppable; });
    if (oldest != frames_.end()) {
      frames_.erase(oldest);
      ++dropped_;
    } else if (frame.droppable) {
      ++dropped_;
      return true;  // counted as lost for this client, not an error
    } else {
      return false;
    }
  }
  frames_.push_back(std::move(frame));
  return true;
}

}  // namespace bikesim::bridge
