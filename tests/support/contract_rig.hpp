#pragma once
// ContractRig: a hal::Rig that forwards to another and checks the RT contract of hal/rig.hpp: while armed, a
// lifecycle call (start, stop, error, describe) made from the thread that makes the cycle calls is a
// violation (counted, and the call is still forwarded so that the test sees the effect). Header-only,
// allocation-free in the cycle calls.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "bikesim/hal/rig.hpp"

namespace bikesim::test {

class ContractRig final : public hal::Rig {
 public:
  explicit ContractRig(hal::Rig& inner) : inner_(inner) {}

  void arm(bool on) { armed_.store(on); }
  [[nodiscard]] std::uint64_t violations() const { return violations_.load(); }
  [[nodiscard]] std::uint64_t cycle_calls() const { return cycle_calls_.load(); }

  bool start() override {
    check_lifecycle();
    return inner_.start();
  }
  void stop() override {
    check_lifecycle();
    inner_.stop();
  }
  [[nodiscard]] std::string error() const override {
    check_lifecycle();
    return inner_.error();
  }
  [[nodiscard]] std::string describe(const hal::RigFault& f) const override {
    check_lifecycle();
    return inner_.describe(f);
  }

  hal::RigMeasurement read() override {
    note_cycle_thread();
    return inner_.read();
  }
  void command(double rate) override {
    note_cycle_thread();
    inner_.command(rate);
  }
  void command_torque(double torque_Nm) override {
    note_cycle_thread();
    inner_.command_torque(torque_Nm);
  }
  [[nodiscard]] bool torque_mode() const override { return inner_.torque_mode(); }
  void end_cycle(std::uint64_t period_ns) override {
    note_cycle_thread();
    inner_.end_cycle(period_ns);
  }
  void request_enable() override {
    note_cycle_thread();
    inner_.request_enable();
  }
  void request_disable(bool fault) override {
    note_cycle_thread();
    inner_.request_disable(fault);
  }
  void present(const VirtualView& view) override { inner_.present(view); }
  [[nodiscard]] hal::RigStatus status() const override { return inner_.status(); }
  [[nodiscard]] hal::RigFault fault() const override { return inner_.fault(); }

 private:
  void note_cycle_thread() {
    if (!armed_.load(std::memory_order_relaxed)) return;
    cycle_thread_.store(std::this_thread::get_id(), std::memory_order_relaxed);
    cycle_calls_.fetch_add(1, std::memory_order_relaxed);
  }
  void check_lifecycle() const {
    if (armed_.load() && cycle_thread_.load() == std::this_thread::get_id()) violations_.fetch_add(1);
  }

  hal::Rig& inner_;
  std::atomic<bool> armed_{false};
  std::atomic<std::thread::id> cycle_thread_{};
  std::atomic<std::uint64_t> cycle_calls_{0};
  mutable std::atomic<std::uint64_t> violations_{0};
};

}  // namespace bikesim::test
