// bikesimctl's command line: every option and subcommand, and the parse (exit code 2 for a bad command
// line). The only file of bikesimctl with CLI11: the commands' work is in the *_command*.cpp files, which
// take their options as the plain structs of commands.hpp and dds_output.hpp.
#include <CLI/CLI.hpp>
#include <tuple>

#include "bikesim/config/daemon_paths.hpp"
#include "bikesim/config/rig_id.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/tools/finite_range.hpp"
#include "bikesim/tools/stdout_check.hpp"
#include "commands.hpp"
#include "dds_commands.hpp"

namespace bikesim::ctl {

namespace {

using tools::finite_in_range;

constexpr double kMaxDuration_s =
    31'536'000.0;  // a year: record's --duration and --wait stay well inside the clocks' range
constexpr double kMaxAckTimeout_s = 3600.0;

// --ring/--socket (or their environment variables) win; else --config FILE's [ipc]; else the daemon's
// defaults.
void resolve_daemon_paths(CtlContext& ctx, const CLI::Option& ring, const CLI::Option& socket) {
  const config::DaemonPaths found = config::daemon_paths(ctx.config_path);
  if (ring.count() == 0) ctx.ring_path = found.ring_path;
  if (socket.count() == 0) ctx.socket_path = found.control_socket;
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

// The options of dds-status, which `status --dds` shares. Parsed options live as long as the App.
StatusCommandOptions& dds_status_options() {
  static StatusCommandOptions options;
  return options;
}

void add_status_commands(CLI::App& app, CtlContext& ctx) {
  auto* status = app.add_subcommand("status", "Show state, speed, roll/steer angles, faults and loop timing");
  status->add_flag("--json", ctx.json, "Print the status as JSON");
  // `status --dds` is for hosts without the daemon's ring (e.g. the visualization PC): the DDS Status topic
  // instead of the ring's status (same options as dds-status).
  static bool dds = false;
  status->add_flag("--dds", dds, "Also read bikesim/status over DDS (see dds-status)");
  add_participant_options(status, dds_status_options().participant);
  status->callback(
      [&ctx] { ctx.exit_code = dds ? run_ring_dds_status(ctx, dds_status_options()) : run_status(ctx); });

  auto* watch = app.add_subcommand("watch", "Refreshing one-screen status view (Ctrl-C to stop)");
  static double rate_hz = 10.0;
  static long count = 0;
  watch->add_option("--rate-hz", rate_hz, "Refresh rate")
      ->capture_default_str()
      ->check(finite_in_range(0.1, true, 100.0));
  watch->add_option("--count", count, "Stop after this many refreshes (0: until Ctrl-C)")
      ->capture_default_str();
  watch->callback([&ctx] { ctx.exit_code = run_watch(ctx, rate_hz, count); });

  auto* stats = app.add_subcommand("stats", "Wake-up latency histogram of the 1 kHz loop");
  static bool all_bins = false;
  stats->add_flag("--json", ctx.json, "Print the histogram as JSON");
  stats->add_flag("--all-bins", all_bins, "Also list empty bins");
  stats->callback([&ctx] { ctx.exit_code = run_stats(ctx, all_bins); });
}

void add_record_command(CLI::App& app, CtlContext& ctx) {
  static RecordOptions opt;
  auto* rec =
      app.add_subcommand("record",
                         "Write every 1 kHz cycle to a CSV file (header row, SI units); prints how many "
                         "samples were written and lost, exits 5 if any were lost");
  rec->add_option("file", opt.file, "Output CSV file ('-' for stdout)")->required();
  rec->add_option("--duration", opt.duration_s,
                  "Record this many seconds of cycles (default: until Ctrl-C or the "
                  "daemon stops)")
      ->check(finite_in_range(0.0, true, kMaxDuration_s));
  rec->add_option("--wait", opt.wait_s, "Wait up to this many seconds for the daemon to start")
      ->check(finite_in_range(0.0, true, kMaxDuration_s));
  rec->add_flag("--force", opt.force,
                "Replace FILE if it exists (without it an existing file is never touched)");
  rec->add_flag("--from-oldest", opt.from_oldest,
                "Start with the oldest cycle still in the ring (up to ~16 s back) instead of the next one");
  rec->callback([&ctx] { ctx.exit_code = run_record(ctx, opt); });
}

void add_trial_command(CLI::App& app, CtlContext& ctx) {
  static TrialOptions opt;
  auto* trial = app.add_subcommand("trial", "Trial protocols against the running daemon (docs/protocols.md)");
  trial->require_subcommand(1);
  auto* trial_run =
      trial->add_subcommand("run",
                            "Run PROTOCOL: its commands at their cycles, every cycle recorded into "
                            "the run folder --out (docs/run-folder.md); Ctrl-C aborts");
  trial_run->add_option("protocol", opt.protocol, "Trial protocol file (TOML)")->required();
  trial_run->add_option("--subject", opt.subject, "Subject id, written to run.json")->required();
  trial_run->add_option("--out", opt.out, "Run folder to create (refused if it exists, unless --force)")
      ->required();
  trial_run->add_flag("--force", opt.force, "Replace the files of an existing run folder");
  trial_run->add_option("--seed", opt.seed,
                        "Seed of the random pulse times and signs (overrides [protocol].seed)");
  trial_run->callback([&ctx] { ctx.exit_code = run_trial(ctx, opt); });
}

void add_control_commands(CLI::App& app, CtlContext& ctx) {
  static AckOptions ack;
  auto add_wait_options = [](CLI::App* sub) {
    sub->add_flag("--no-wait", ack.no_wait, "Send the command and do not wait for the loop's decision");
    sub->add_option(
           "--ack-timeout-s", ack.ack_timeout_s,
           "The command's deadline: the loop must take it within this time, else it is dropped, never "
           "applied; also how long to wait for the decision (0, 3600] [s]")
        ->capture_default_str()
        ->check(finite_in_range(0.0, false, kMaxAckTimeout_s));
  };

  static double speed_mps = 0.0;
  auto* set_speed = app.add_subcommand("set-speed", "Set the virtual bicycle's forward speed");
  set_speed->add_option("speed_mps", speed_mps, "Speed [m/s] (range from the daemon's config)")->required();
  add_wait_options(set_speed);
  set_speed->callback([&ctx] { ctx.exit_code = run_set_speed(ctx, ack, speed_mps); });

  static std::vector<double> x0_deg;
  auto* reset = app.add_subcommand("reset", "Reset the virtual bicycle (upright, or to --x0-deg)");
  reset
      ->add_option("--x0-deg", x0_deg,
                   "Initial state phi,delta [deg],phidot,deltadot [deg/s], e.g. 22.72,13.15,29.94,42.86")
      ->delimiter(',')
      ->expected(4);
  add_wait_options(reset);
  reset->callback([&ctx] { ctx.exit_code = run_reset(ctx, ack, x0_deg); });

  for (const auto& [name, cmd, help] :
       {std::tuple{"pause", "pause", "Pause the simulation (handlebars held still)"},
        std::tuple{"resume", "resume", "Resume a paused simulation"},
        std::tuple{"clear-fault", "clear_fault", "Clear a FAULT after its cause was fixed"}}) {
    auto* sub = app.add_subcommand(name, help);
    add_wait_options(sub);
    const std::string command = cmd;
    sub->callback([&ctx, command] { ctx.exit_code = run_plain_command(ctx, ack, command); });
  }

  auto* shutdown = app.add_subcommand("shutdown", "Stop the daemon (motor stopped, drive disabled)");
  shutdown->callback([&ctx] { ctx.exit_code = run_plain_command(ctx, ack, "shutdown"); });

  static PerturbOptions perturb_opt;
  auto* perturb = app.add_subcommand("perturb", "Apply a torque pulse to the virtual bicycle");
  auto* roll_flag =
      perturb->add_flag("--roll", perturb_opt.roll, "Roll-torque pulse (T_phi: a push sideways)");
  auto* steer_flag = perturb->add_flag("--steer", perturb_opt.steer, "Steer-torque pulse (added to T_delta)");
  roll_flag->excludes(steer_flag);
  perturb->add_option("--amplitude-nm", perturb_opt.amplitude_Nm, "Torque [N m] (sign = direction)")
      ->required();
  perturb->add_option("--duration-s", perturb_opt.duration_s, "Pulse length [s]")->required();
  add_wait_options(perturb);
  perturb->add_option("--shape", perturb_opt.shape, "Pulse shape: rectangular or half-sine")
      ->check(CLI::IsMember({"rectangular", "half-sine"}))
      ->capture_default_str();
  for (CLI::App* sub : {perturb, set_speed}) {
    sub->add_option(
        "--at-cycle", ack.at_cycle,
        "Apply it before the sample of this loop cycle (rejected if the loop is past it); the reply "
        "comes then, so --ack-timeout-s must reach that far");
  }
  perturb->callback([&ctx] { ctx.exit_code = run_perturb(ctx, ack, perturb_opt); });
}

void add_calibrate_commands(CLI::App& app, CtlContext& ctx) {
  static CalibrateOptions opt;
  auto* cal =
      app.add_subcommand("calibrate", "Calibrate the steer torque sensor from the daemon's state ring");
  cal->require_subcommand(1);
  const auto common = [](CLI::App* c) {
    c->add_option("--config", opt.config, "The daemon's config file (its drop-ins go to FILE.d/)")
        ->capture_default_str();
    c->add_option("--duration-s", opt.duration_s, "How long to measure [s]")
        ->capture_default_str()
        ->check(finite_in_range(0.5, true, 120.0));
    c->add_flag("--write", opt.write,
                "Write the values into the drop-in FILE.d/50-<name>.toml (else print them)");
  };
  auto* zero = cal->add_subcommand("torque-zero",
                                   "Hands off: the sensor's offset and its spread; refused while RUNNING or "
                                   "if the bars move. Prints the config "
                                   "line (rig.can.steer_torque_zero_counts, or the virtual sensor's offset)");
  common(zero);
  zero->add_option("--max-steer-motion-deg", opt.max_steer_motion_deg,
                   "Refuse if the bars move more than this")
      ->capture_default_str()
      ->check(finite_in_range(0.0, false, 360.0));
  zero->callback([&ctx] { ctx.exit_code = run_calibration(ctx, opt, false); });
  auto* sign = cal->add_subcommand(
      "torque-sign",
      "With the drive disabled (run.enable_drive = false), twist the bars: checks T_S against the steer "
      "acceleration (eq. 2) and prints the scale sign to use; refused while RUNNING or with the drive "
      "enabled");
  common(sign);
  sign->callback([&ctx] { ctx.exit_code = run_calibration(ctx, opt, true); });
}

// pose, dds-status (dds_commands.cpp).
void add_dds_commands(CLI::App& app, CtlContext& ctx) {
  // Parsed options live as long as the App (main() keeps it until exit).
  static PoseCommandOptions pose;
  StatusCommandOptions& status = dds_status_options();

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
      ->check(finite_in_range(0.0, false, 3.6e6));
  pose.timeout_s = 5.0;
  p->add_option("--timeout-s", pose.timeout_s,
                "Exit 3 when no sample arrives for this long (0: wait forever) [s]")
      ->capture_default_str()
      ->check(finite_in_range(0.0, true, 86400.0));
  p->add_option("--rate-hz", pose.pose_rate_hz, "Nominal publish rate, for loss from cycle gaps [Hz]")
      ->capture_default_str()
      ->check(finite_in_range(0.0, false, 10000.0));
  add_rig_option(p, pose.rig_id);
  add_participant_options(p, pose.participant);
  p->callback([&ctx] { ctx.exit_code = run_pose(ctx, pose); });

  auto* s =
      app.add_subcommand("dds-status",
                         "Read the DDS topic bikesim/status (no state ring needed: works on a remote host).\n"
                         "The last status arrives at once (RELIABLE + TRANSIENT_LOCAL).");
  s->add_option("--count", status.count, "Statuses to print (0: until Ctrl-C)")->capture_default_str();
  s->add_flag("--json", ctx.json, "JSON lines");
  s->add_option("--timeout-s", status.timeout_s, "Exit 3 when no status arrives for this long [s]")
      ->capture_default_str()
      ->check(finite_in_range(0.0, false, 86400.0));
  add_rig_option(s, status.rig_id);
  add_participant_options(s, status.participant);
  s->callback([&ctx] { ctx.exit_code = run_dds_status(ctx, dds_status_options()); });
}

}  // namespace

int run(int argc, char** argv) {
  CtlContext ctx;
  CLI::App app{
      "bikesimctl: watch and control a running bikesimd (the 1 kHz bicycle simulator daemon).\n"
      "\n"
      "Reading (status, watch, stats, record) uses the daemon's state ring in shared memory; it never "
      "disturbs\n"
      "the daemon. Commands (set-speed, reset, pause, ...) go to its control socket and need membership in\n"
      "group bikesim.\n"
      "\n"
      "Examples:\n"
      "  bikesimctl status                      state, speed, roll/steer, fault, loop timing\n"
      "  bikesimctl watch                       the same, refreshed 10 times a second (Ctrl-C to stop)\n"
      "  bikesimctl record run1.csv --duration 30   every 1 kHz cycle for 30 s into a CSV file\n"
      "  bikesimctl set-speed 5.5               change the virtual bicycle's forward speed [m/s]\n"
      "  bikesimctl perturb --roll --amplitude-nm 20 --duration-s 0.1   a roll-torque push\n"
      "  bikesimctl calibrate torque-zero --write   the torque sensor's zero into /etc/bikesim/rig.toml.d/\n"
      "\n"
      "Finding the daemon: --ring/--socket (or BIKESIM_RING/BIKESIM_SOCKET) if given; else the [ipc] keys "
      "of\n"
      "--config FILE (or BIKESIM_CONFIG); else the defaults of bikesimd, /run/bikesim/state and\n"
      "/run/bikesim/control.sock, which the installed service and tools/run-main use.\n"
      "\n"
      "Exit codes: 0 ok, 1 error, 2 bad command line, 3 bikesimd not running, 4 command rejected,\n"
      "5 record lost samples, 6 daemon restarted during record, 7 no reply in time: outcome unknown,\n"
      "8 no change (the daemon already was in the state the command asks for), 9 trial aborted,\n"
      "78 the --config file is bad.",
      "bikesimctl"};
  app.require_subcommand(1);
  const config::DaemonPaths defaults = config::daemon_paths("");
  auto* ring = app.add_option("--ring", ctx.ring_path,
                              "State ring file of the daemon [default: from --config, else " +
                                  defaults.ring_path + "]")
                   ->envname("BIKESIM_RING");
  auto* socket = app.add_option("--socket", ctx.socket_path,
                                "Control socket of the daemon [default: from --config, else " +
                                    defaults.control_socket + "]")
                     ->envname("BIKESIM_SOCKET");
  app.add_option("--config", ctx.config_path,
                 "The daemon's configuration file: take the ring and socket from [ipc]")
      ->envname("BIKESIM_CONFIG");
  app.parse_complete_callback([&ctx, ring, socket] { resolve_daemon_paths(ctx, *ring, *socket); });
  app.add_flag("--json", ctx.json, "Print machine-readable JSON instead of text");
  app.add_option("--max-heartbeat-age-s", ctx.max_heartbeat_age_s,
                 "Consider the daemon dead when its heartbeat is older than this [s], or at once when its "
                 "pid is gone "
                 "(0: neither check; post-mortem reads)")
      ->capture_default_str()
      ->check(tools::finite_in_range(0.0, true, 3600.0));

  add_status_commands(app, ctx);
  add_record_command(app, ctx);
  add_trial_command(app, ctx);
  add_control_commands(app, ctx);
  add_calibrate_commands(app, ctx);
  add_dds_commands(app, ctx);

  app.set_version_flag("--version", platform::version_text("bikesimctl"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return tools::finish_stdout("bikesimctl", rc == 0 ? 0 : kExitUsage);
  }
  return tools::finish_stdout_after_command("bikesimctl", ctx.exit_code, ctx.command_outcome.c_str());
}

}  // namespace bikesim::ctl
