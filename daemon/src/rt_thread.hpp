#pragma once
// The RT thread of bikesimd: SCHED_FIFO is set on it alone, after every other thread (logger, socket, DDS)
// exists, by the thread itself (loop::prepare_rt_thread). Stopped (the loop's stop flag) and joined on
// destruction, so that no exit path leaves the loop running while what it uses (rig, ring, queues) is torn
// down.
#include <thread>

#include "bikesim/loop/rt_loop.hpp"
#include "bikesim/loop/rt_setup.hpp"

namespace bikesim::daemon {

class RtThread {
 public:
  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  ~RtThread();

  // Starts the thread and waits until it has set itself up. It then runs `loop`, unless the set-up was
  // incomplete and `require_rt`: then it has ended and running() is false. Returns the set-up's result.
  loop::RtSetupResult start(loop::RtLoop& loop, const loop::RtSetupConfig& config, bool require_rt);
  [[nodiscard]] bool running() const { return running_; }
  // Waits for the loop to end (it ends by itself, or after loop.stop()).
  void join();

 private:
  loop::RtLoop* loop_ = nullptr;
  std::thread thread_;
  bool running_ = false;
};

}  // namespace bikesim::daemon
