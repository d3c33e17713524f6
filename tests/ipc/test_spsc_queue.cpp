// SpscQueue: FIFO order, full/empty, and a two-thread run where every element arrives once, in order.
#include <doctest/doctest.h>

#include <cstdint>
#include <thread>

#include "bikesim/ipc/control_command.hpp"
#include "bikesim/ipc/spsc_queue.hpp"

using namespace bikesim::ipc;

TEST_CASE("SpscQueue: capacity, order, full and empty") {
  SpscQueue<int, 4> q;
  int v = -1;
  CHECK_FALSE(q.try_pop(v));
  CHECK(v == -1);
  for (int i = 0; i < 4; ++i) CHECK(q.try_push(i));
  CHECK_FALSE(q.try_push(99));
  CHECK(q.size() == 4);
  for (int i = 0; i < 4; ++i) {
    REQUIRE(q.try_pop(v));
    CHECK(v == i);
  }
  CHECK_FALSE(q.try_pop(v));
  // Wrap around many times.
  for (int i = 0; i < 100; ++i) {
    CHECK(q.try_push(i));
    REQUIRE(q.try_pop(v));
    CHECK(v == i);
  }
}

TEST_CASE("SpscQueue: two threads, 2 million elements, each once and in order") {
  struct Item {
    std::uint64_t seq;
    std::uint64_t check;
  };
  static SpscQueue<Item, 64> q;  // small capacity: the producer is often blocked on full
  constexpr std::uint64_t kCount = 2'000'000;
  std::thread producer([] {
    for (std::uint64_t i = 0; i < kCount;) {
      if (q.try_push({i, ~i})) {
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0, corrupt = 0, out_of_order = 0;
  Item item{};
  while (expected < kCount) {
    if (!q.try_pop(item)) {
      std::this_thread::yield();
      continue;
    }
    if (item.check != ~item.seq) ++corrupt;
    if (item.seq != expected) ++out_of_order;
    expected = item.seq + 1;
  }
  producer.join();
  CHECK(corrupt == 0);
  CHECK(out_of_order == 0);
  CHECK(expected == kCount);
  CHECK(q.empty());
}

TEST_CASE("CommandQueue carries ControlCommand by value") {
  static CommandQueue q;
  ControlCommand c;
  c.seq = 7;
  c.kind = CommandKind::kPerturb;
  c.perturb_axis = PerturbAxis::kSteer;
  c.amplitude_Nm = -2.5;
  c.duration_s = 0.2;
  REQUIRE(q.try_push(c));
  ControlCommand out;
  REQUIRE(q.try_pop(out));
  CHECK(out.seq == 7);
  CHECK(out.kind == CommandKind::kPerturb);
  CHECK(out.perturb_axis == PerturbAxis::kSteer);
  CHECK(out.amplitude_Nm == -2.5);
  CHECK(out.duration_s == 0.2);
}
