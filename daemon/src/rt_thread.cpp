#include "rt_thread.hpp"

#include <atomic>
#include <chrono>

namespace bikesim::daemon {

RtThread::~RtThread() {
  if (loop_ != nullptr && thread_.joinable()) loop_->stop();
  join();
}

loop::RtSetupResult RtThread::start(loop::RtLoop& loop, const loop::RtSetupConfig& config, bool require_rt) {
  loop_ = &loop;
  std::atomic<int> status{0};  // 0 pending, 1 running, 2 refused
  loop::RtSetupResult setup;
  thread_ = std::thread([&loop, &config, require_rt, &status, &setup] {
    setup = loop::prepare_rt_thread(config);
    if (!setup.complete() && require_rt) {
      status.store(2);
      return;
    }
    status.store(1);
    loop.run();
  });
  while (status.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  running_ = status.load() == 1;
  if (!running_) join();
  return setup;  // written by the thread before it stored the status
}

void RtThread::join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace bikesim::daemon
