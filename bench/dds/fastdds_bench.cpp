// bikesim-dds-bench-fastdds: pose end-to-end latency, loss and publisher write() cost of the shipped stack:
// bikesim-dds-testpub (the daemon's PosePublisher: 120 Hz, BEST_EFFORT, KEEP_LAST 1, sync) in a child
// process, PoseSubscriber here, both with the given profile of config/dds-local.xml. Latency = receive -
// stamp_ns, where the publisher stamps when it reads the (synthetic) sample, just before write(). Run via
// tests/support/netns-run.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include "bench_report.hpp"
#include "bikesim/dds/subscribers.hpp"

extern char** environ;

int main(int argc, char** argv) {
  using namespace bikesim;
  CLI::App app{"Fast DDS pose benchmark (bikesim's publisher and subscriber, two processes)"};
  dds::bench::RunOptions run;
  run.domain = 130;
  std::string profile = "bikesim_local";
  dds::bench::add_run_options(app, run);
  app.add_option("--profile", profile, "participant profile of config/dds-local.xml");
  CLI11_PARSE(app, argc, argv);
  if (!dds::bench::loopback_only()) return 2;
  const double seconds = run.seconds, warmup_s = run.warmup_s;
  const std::uint32_t domain = run.domain;

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return 1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::vector<std::string> args{BIKESIM_DDS_TESTPUB, "--domain", std::to_string(domain), "--profile",
                                profile};
  std::vector<char*> argv_c;
  for (auto& a : args) argv_c.push_back(a.data());
  argv_c.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, argv_c[0], &actions, nullptr, argv_c.data(), environ) != 0) {
    std::cerr << "cannot start " << args[0] << '\n';
    return 1;
  }
  close(fds[1]);

  int rc = 0;
  try {
    dds::PoseSubscriberOptions options;
    options.participant.domain_id = domain;
    options.participant.profile_name = profile;
    options.participant.require_loopback_only = true;
    options.depth = 64;
    dds::PoseSubscriber sub(options);
    dds::PoseStreamOptions stream;
    stream.max_age_ns = 100'000'000;
    dds::PoseStreamStats stats(stream);
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const auto measure_from = start + std::chrono::duration<double>(warmup_s);
    const auto end = measure_from + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      dds::ReceivedPose r;
      if (!sub.take(r, std::chrono::milliseconds(100))) continue;
      if (Clock::now() >= measure_from) stats.observe(r.pose, r.receive_realtime_ns);
    }
    kill(child, SIGTERM);
    // The publisher's statistics line (write() cost over its whole run).
    std::string buffer;
    nlohmann::json pub_stats;
    const auto wait_until = Clock::now() + std::chrono::seconds(5);
    while (Clock::now() < wait_until && pub_stats.is_null()) {
      pollfd p{fds[0], POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) continue;
      char chunk[4096];
      const auto n = read(fds[0], chunk, sizeof chunk);
      if (n <= 0) break;
      buffer.append(chunk, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = buffer.find('\n')) != std::string::npos) {
        auto j = nlohmann::json::parse(buffer.substr(0, nl), nullptr, false);
        buffer.erase(0, nl + 1);
        if (j.is_object() && j.value("type", "") == "publisher_stats") pub_stats = j;
      }
    }
    const auto pub = dds::bench::publisher_stats(pub_stats, "poses_written", "missed_deadlines");
    std::cout << dds::bench::report("Fast DDS 2.9.1",
                                    profile == "bikesim_local_shm" ? "SHM" : "UDPv4 127.0.0.1", seconds,
                                    stats.total(), pub)
                     .dump()
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "bikesim-dds-bench-fastdds: " << e.what() << '\n';
    kill(child, SIGKILL);
    rc = 1;
  }
  int status = 0;
  waitpid(child, &status, 0);
  return rc;
}
