// Runs in the PREEMPT_RT guest (ctest vcan.test_vm_rt_kernel, --rt): the daemon's real-time start-up works
// there. No timing is asserted (the guest is emulated, without KVM).
#include <doctest/doctest.h>
#include <sched.h>
#include <sys/mman.h>

#include <cstdlib>
#include <fstream>
#include <string>

TEST_CASE("the guest runs a PREEMPT_RT kernel") {
  std::ifstream realtime("/sys/kernel/realtime");
  REQUIRE_MESSAGE(realtime.good(), "/sys/kernel/realtime missing: not a PREEMPT_RT kernel");
  int value = 0;
  realtime >> value;
  CHECK(value == 1);
}

TEST_CASE("mlockall and SCHED_FIFO work") {
  int flags = MCL_CURRENT | MCL_FUTURE;
#if defined(__SANITIZE_ADDRESS__)
  // ASan reserves terabytes of shadow memory: lock pages as they are touched instead of populating it all.
  flags |= MCL_ONFAULT;
#endif
  REQUIRE(mlockall(flags) == 0);
  sched_param param{};
  param.sched_priority = 80;
  REQUIRE(sched_setscheduler(0, SCHED_FIFO, &param) == 0);
  CHECK(sched_getscheduler(0) == SCHED_FIFO);
  sched_param now{};
  REQUIRE(sched_getparam(0, &now) == 0);
  CHECK(now.sched_priority == 80);
  param.sched_priority = 0;
  CHECK(sched_setscheduler(0, SCHED_OTHER, &param) == 0);
  CHECK(munlockall() == 0);
}

TEST_CASE("chrt -f 80 runs a command under SCHED_FIFO") {
  CHECK(std::system("chrt -f 80 true") == 0);
  CHECK(std::system("chrt -f 80 sh -c 'chrt -p $$ | grep -q SCHED_FIFO'") == 0);
}
