// bikesimctl's DDS subcommands (issue 6, docs/design.md §9), on bikesim_dds:
//   pose [--rig ID] [--count N] [--json] [--summary] [--max-age-ms A] [--timeout-s T]   subscribe to
//   bikesim/pose dds-status [--rig ID] [--count N] [--json] [--timeout-s T]      read bikesim/status (works
//   on remote hosts) status --dds                                                           the ring status,
//   then bikesim/status
// All use the host-local profile (config/dds-local.xml) unless --dds-profile-file/--dds-profile say
// otherwise.
#include "dds_commands.hpp"

#include <iostream>

#include "bikesim/config/rig_id.hpp"
#include "bikesim/tools/finite_range.hpp"
#include "commands.hpp"
#include "dds_output.hpp"

namespace bikesim::ctl {
namespace {

// How the read ended, or its set-up error -> bikesimctl exit code.
template <typename Run>
int exit_code_of(Run&& run) {
  try {
    switch (run()) {
      case StreamEnd::kDone: return kExitOk;
      case StreamEnd::kTimedOut:
        return kExitNotRunning;  // nobody publishes: no daemon (or another domain/profile)
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
  }
  return kExitError;
}

// --rig ID: only that rig's samples (the DDS key rig_id, the daemon's dds.rig_id).
void add_rig_option(CLI::App* sub, std::string& rig_id) {
  sub->add_option("--rig", rig_id,
                  "Only the rig with this rig_id (the daemon's dds.rig_id); default: every rig")
      ->check([](const std::string& id) {
        const std::string why = config::rig_id_problem(id);
        return why.empty() ? std::string() : "rig id \"" + id + "\" " + why;
      });
}

void add_participant_options(CLI::App* sub, dds::ParticipantOptions& p) {
  sub->add_option("--domain", p.domain_id, "DDS domain id (the daemon's dds.domain_id)")
      ->envname("BIKESIM_DDS_DOMAIN")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  sub->add_option(
      "--dds-profile-file", p.profile_file,
      "Fast DDS XML profile file (default: $BIKESIM_DDS_PROFILES_FILE, else the installed dds-local.xml)");
  sub->add_option("--dds-profile", p.profile_name, "Participant profile in that file")->capture_default_str();
  sub->add_flag(
      "--allow-remote{false}", p.confine_to_host,
      "Accept a profile that can reach other hosts (e.g. bikesim_lab in dds-lab.xml); default: refuse it");
}

// The subcommand's run: the global --json, Ctrl-C ends the stream, its end as exit code.
template <typename Options>
void set_stream_callback(CLI::App* sub, CtlContext& ctx, Options& options,
                         StreamEnd (*run)(const Options&, std::ostream&, std::ostream&,
                                          const std::atomic<bool>*)) {
  sub->callback([&ctx, &options, run] {
    options.json = ctx.json;
    install_interrupt_handler();
    ctx.exit_code =
        exit_code_of([&options, run] { return run(options, std::cout, std::cerr, &g_interrupted); });
  });
}

}  // namespace

void add_dds_commands(CLI::App& app, CtlContext& ctx) {
  // Parsed options live as long as the App (main() keeps it until exit).
  static PoseCommandOptions pose;
  static StatusCommandOptions status;

  auto* p = app.add_subcommand(
      "pose",
      "Subscribe to the DDS topic bikesim/pose (120 Hz) and print samples, or one line per\n"
      "second with rate, loss (from cycle gaps) and latency p50/p99/max (from stamp_ns).\n"
      "Samples older than --max-age-ms are reported STALE, not shown as live.");
  p->add_option("--count", pose.count, "Exit 0 after N live samples (0: until Ctrl-C)")
      ->capture_default_str();
  p->add_flag("--json", ctx.json, "JSON lines ({\"type\":\"pose\"|\"window\"|\"summary\",...})");
  p->add_flag("--summary", pose.summary, "One line per second instead of every sample");
  p->add_option("--max-age-ms", pose.max_age_ms, "Older samples are stale [ms]")
      ->capture_default_str()
      ->check(tools::finite_in_range(0.0, false, 3.6e6));
  pose.timeout_s = 5.0;
  p->add_option("--timeout-s", pose.timeout_s,
                "Exit 3 when no sample arrives for this long (0: wait forever) [s]")
      ->capture_default_str()
      ->check(tools::finite_in_range(0.0, true, 86400.0));
  p->add_option("--rate-hz", pose.pose_rate_hz, "Nominal publish rate, for loss from cycle gaps [Hz]")
      ->capture_default_str()
      ->check(tools::finite_in_range(0.0, false, 10000.0));
  add_rig_option(p, pose.rig_id);
  add_participant_options(p, pose.participant);
  set_stream_callback(p, ctx, pose, run_pose_command);

  auto* s =
      app.add_subcommand("dds-status",
                         "Read the DDS topic bikesim/status (no state ring needed: works on a remote host).\n"
                         "The last status arrives at once (RELIABLE + TRANSIENT_LOCAL).");
  s->add_option("--count", status.count, "Statuses to print (0: until Ctrl-C)")->capture_default_str();
  s->add_flag("--json", ctx.json, "JSON lines");
  s->add_option("--timeout-s", status.timeout_s, "Exit 3 when no status arrives for this long [s]")
      ->capture_default_str()
      ->check(tools::finite_in_range(0.0, false, 86400.0));
  add_rig_option(s, status.rig_id);
  add_participant_options(s, status.participant);
  set_stream_callback(s, ctx, status, run_status_command);

  // `status --dds`: after the ring status, the status as published on DDS (same options as dds-status).
  CLI::App* ring_status = nullptr;
  try {
    ring_status = app.get_subcommand("status");
  } catch (const CLI::OptionNotFound&) {
  }
  if (ring_status != nullptr) {
    ring_status->add_flag("--dds", ctx.status_dds, "Also read bikesim/status over DDS (see dds-status)");
    add_participant_options(ring_status, status.participant);
    ctx.dds_status = [](const CtlContext& c) {
      auto options = status;
      options.json = c.json;
      options.count = 1;
      return exit_code_of(
          [&options] { return run_status_command(options, std::cout, std::cerr, &g_interrupted); });
    };
  }
}

}  // namespace bikesim::ctl
