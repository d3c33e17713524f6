// bikesimctl trial run PROTOCOL --subject ID --out DIR: a trial protocol against the running daemon. Every
// command goes with an at_cycle (the loop applies it before that cycle's sample, docs/design.md §14), sent up
// to kSendAheadCycles ahead; every cycle of the trial is recorded from the state ring into the run folder
// (docs/run-folder.md), with each command's requested and applied cycle as the loop replied. Ctrl-C cancels
// what is still scheduled, ends the recording and marks the run aborted.
#include "bikesim/trial/trial_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include "bikesim/config/protocol_file.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/control_client.hpp"
#include "bikesim/trial/run_metadata.hpp"
#include "bikesim/trial/trial_recorder.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

using nlohmann::json;

constexpr std::uint64_t kSendAheadCycles =
    2000;                                    // at most this far ahead of the loop (cancellable on Ctrl-C)
constexpr std::size_t kMaxInFlight = 48;     // below the daemon's queue (64) and schedule (256)
constexpr std::uint64_t kLeadCycles = 1000;  // the trial's first cycle: this far after the newest sample
// The daemon closes connections that send nothing for ipc.control_idle_timeout_s (default 5 s): a status
// request now and then keeps the trial's connection, between commands that may be many seconds apart.
constexpr auto kKeepAlive = std::chrono::milliseconds(500);

// One protocol action on its way through the daemon.
struct Sent {
  std::uint64_t seq = 0;  // from the "scheduled" reply
  bool decided = false;
};

// The action's command at its cycle, with the trial's id for its replies.
json request_for(const core::TrialAction& a, std::uint64_t at_cycle, std::size_t id, double dt_s) {
  ipc::ControlCommand c = trial::command_for(a, dt_s);
  c.has_at_cycle = true;
  c.at_cycle = at_cycle;
  json j = ipc::command_to_json(c);
  j["id"] = id;
  return j;
}

class TrialSession {
 public:
  TrialSession(CtlContext& ctx, const TrialOptions& o) : ctx_(ctx), o_(o) {}
  int run();

 private:
  int prepare();
  void pump_samples();
  bool send_due();
  bool take_replies(std::chrono::milliseconds wait);
  void cancel_scheduled();
  void record_outcome(std::size_t index, const json& reply);
  int finish();

  CtlContext& ctx_;
  const TrialOptions& o_;
  config::Config cfg_;
  config::ProtocolFile protocol_;
  core::TrialSchedule schedule_;
  std::optional<ipc::StateRingReader> reader_;
  std::optional<ipc::ControlClient> client_;
  std::optional<trial::TrialRecorder> recorder_;
  std::vector<Sent> sent_;
  std::size_t next_ = 0, in_flight_ = 0;
  std::uint64_t first_cycle_ = 0, newest_cycle_ = 0, start_ns_ = 0;
  bool done_ = false, write_ok_ = true;
  std::string end_reason_ = "protocol completed";
  int exit_code_ = kExitOk;
};

int TrialSession::prepare() {
  try {
    cfg_ = ctx_.config_path.empty() ? config::parse_config("", "built-in defaults")
                                    : config::load_config(ctx_.config_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesimctl trial run: bad configuration: %s\n", e.what());
    return kExitConfig;
  }
  try {  // a bad protocol is a usage error (exit 2), as for `bikesim simulate --protocol`
    protocol_ = config::load_protocol(o_.protocol);
    if (o_.seed) protocol_.protocol.seed = *o_.seed;
    schedule_ = config::schedule_protocol(protocol_, cfg_);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesimctl trial run: %s\n", e.what());
    return kExitUsage;
  }
  reader_ = attach_or_explain(ctx_, default_reader_options(ctx_));
  if (!reader_) return ctx_.exit_code;
  const auto period_ns = static_cast<std::uint64_t>(std::llround(cfg_.simulator.dt_s * 1e9));
  if (reader_->period_ns() != period_ns) {
    std::fprintf(stderr,
                 "bikesimctl trial run: the daemon's period is %llu ns, the config's (%s) %llu ns: give "
                 "the daemon's --config\n",
                 static_cast<unsigned long long>(reader_->period_ns()),
                 ctx_.config_path.empty() ? "built-in defaults" : ctx_.config_path.c_str(),
                 static_cast<unsigned long long>(period_ns));
    return kExitUsage;
  }
  core::CycleRecord latest;
  if (!reader_->latest(latest) || latest.state != static_cast<std::uint64_t>(core::RunState::kRunning)) {
    std::fprintf(stderr, "bikesimctl trial run: the daemon is not RUNNING (state %s); nothing was sent\n",
                 std::string(core::to_string(static_cast<core::RunState>(latest.state))).c_str());
    return kExitRejected;
  }
  auto client = ipc::ControlClient::connect(ctx_.socket_path);
  if (!client) {
    std::fprintf(stderr, "bikesimctl trial run: %s\n", client.error().message.c_str());
    return kExitNotRunning;
  }
  client_.emplace(std::move(client.value()));
  auto folder = ipc::RunFolder::create(o_.out, o_.force);
  if (!folder) {
    std::fprintf(stderr, "bikesimctl trial run: --out %s\n", folder.error().message.c_str());
    return folder.error().code == ipc::ErrorCode::kExists ? kExitUsage : kExitError;
  }
  first_cycle_ = latest.cycle + kLeadCycles;
  recorder_.emplace(std::move(folder.value()), schedule_, first_cycle_, cfg_.simulator.dt_s);
  sent_.resize(schedule_.actions.size());
  return kExitOk;
}

// Every new sample; those of the trial's cycles go to cycles.csv.
void TrialSession::pump_samples() {
  core::CycleRecord r;
  for (;;) {
    const ipc::ReadResult res = reader_->read_next(r);
    if (res.status == ipc::ReadStatus::kEmpty) return;
    if (res.status != ipc::ReadStatus::kOk) continue;  // lapped / torn: counted as lost by the reader
    newest_cycle_ = r.cycle;
    if (r.cycle < first_cycle_) continue;
    if (r.cycle >= first_cycle_ + schedule_.total_cycles) {
      done_ = true;
      return;
    }
    write_ok_ = recorder_->record(r) && write_ok_;
  }
}

// The actions whose cycle is near enough; false when the socket failed.
bool TrialSession::send_due() {
  while (next_ < schedule_.actions.size() && in_flight_ < kMaxInFlight) {
    const core::TrialAction& a = schedule_.actions[next_];
    const std::uint64_t at = first_cycle_ + a.offset_cycle;
    if (at > newest_cycle_ + kSendAheadCycles) return true;
    if (!client_->send_only(request_for(a, at, next_, cfg_.simulator.dt_s))) return false;
    ++next_;
    ++in_flight_;
  }
  return true;
}

void TrialSession::record_outcome(std::size_t index, const json& reply) {
  const core::TrialAction& a = schedule_.actions[index];
  const std::string outcome = reply.value("outcome", "?");
  const auto cycle = reply.value("cycle", std::uint64_t{0});
  const bool applied = outcome == "applied";  // as offline: "no change" has no applied cycle
  recorder_->command({a, first_cycle_ + a.offset_cycle, applied ? std::optional(cycle) : std::nullopt,
                      outcome, reply.value("error", ""), reply.value("seq", std::uint64_t{0})});
  sent_[index].decided = true;
  --in_flight_;
}

// Replies (scheduled, then the final outcome) by the request's id; false when the socket failed.
bool TrialSession::take_replies(std::chrono::milliseconds wait) {
  for (;;) {
    auto reply = client_->receive(wait);
    if (!reply) return false;
    if (!reply.value()) return true;
    wait = std::chrono::milliseconds(0);
    const json& r = *reply.value();
    if (!r.contains("id") || !r["id"].is_number_unsigned() || r["id"].get<std::size_t>() >= sent_.size())
      continue;
    const std::size_t index = r["id"].get<std::size_t>();
    if (r.value("outcome", "") == "scheduled") {
      sent_[index].seq = r.value("seq", std::uint64_t{0});
    } else if (r.value("cmd", "") != "cancel" && !sent_[index].decided) {
      record_outcome(index, r);
    }
  }
}

// Ctrl-C: what waits in the loop's schedule is taken out (each then answers "rejected: cancelled").
void TrialSession::cancel_scheduled() {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (in_flight_ > 0 && std::chrono::steady_clock::now() < until) {
    for (std::size_t i = 0; i < next_; ++i) {
      if (sent_[i].decided || sent_[i].seq == 0) continue;
      (void)client_->send_only(json{{"cmd", "cancel"}, {"seq", sent_[i].seq}, {"id", sent_.size() + i}});
      sent_[i].seq = 0;  // asked once
    }
    if (!take_replies(std::chrono::milliseconds(20))) break;
  }
}

int TrialSession::run() {
  if (const int rc = prepare(); rc != kExitOk) return rc;
  install_interrupt_handler();
  start_ns_ = ipc::realtime_ns();
  std::fprintf(stderr,
               "bikesimctl trial run: %s, %zu commands over %llu cycles from cycle %llu into %s (Ctrl-C "
               "aborts)\n",
               protocol_.protocol.name.c_str(), schedule_.actions.size(),
               static_cast<unsigned long long>(schedule_.total_cycles),
               static_cast<unsigned long long>(first_cycle_), o_.out.c_str());
  auto last_check = std::chrono::steady_clock::now(), last_ping = last_check;
  while (!done_ && write_ok_) {
    if (g_interrupted) {
      end_reason_ = "aborted by the operator (Ctrl-C); the commands still scheduled were cancelled";
      exit_code_ = kExitAborted;
      cancel_scheduled();
      break;
    }
    pump_samples();
    if (!send_due() || !take_replies(std::chrono::milliseconds(1))) {
      end_reason_ = "the control socket failed: the daemon stopped?";
      exit_code_ = kExitError;
      break;
    }
    if (std::chrono::steady_clock::now() - last_ping > kKeepAlive) {
      last_ping = std::chrono::steady_clock::now();
      (void)client_->send_only(json{{"cmd", "status"}, {"id", "keep-alive"}});  // its reply has no number id
    }
    if (std::chrono::steady_clock::now() - last_check > std::chrono::milliseconds(200)) {
      last_check = std::chrono::steady_clock::now();
      if (const auto live = reader_->check(); live != ipc::WriterLiveness::kAlive) {
        end_reason_ = "the daemon stopped (" + std::string(ipc::to_string(live)) + ")";
        exit_code_ = kExitError;
        break;
      }
    }
  }
  if (!write_ok_) {
    end_reason_ = "cycles.csv could not be written";
    exit_code_ = kExitError;
  }
  return finish();
}

int TrialSession::finish() {
  for (std::size_t i = 0; i < schedule_.actions.size(); ++i) {
    if (sent_[i].decided) continue;
    const core::TrialAction& a = schedule_.actions[i];
    recorder_->command({a, first_cycle_ + a.offset_cycle, std::nullopt, i < next_ ? "unknown" : "not sent",
                        i < next_ ? "no decision from the daemon before the trial ended" : end_reason_, 0});
  }
  const bool completed = exit_code_ == kExitOk;
  json run =
      trial::run_header({"daemon", ctx_.ring_path, o_.subject, start_ns_, first_cycle_,
                         "daemon cycles: t_s = cycle * dt_s; start_utc is the wall clock when the trial "
                         "was started, start_cycle its first cycle"},
                        cfg_, protocol_, schedule_);
  run["completed"] = completed;
  run["end_reason"] = end_reason_;
  run["end_utc"] = trial::utc_iso8601(ipc::realtime_ns());
  const std::uint64_t lost = reader_->lost();
  if (auto r = recorder_->finish(run, lost); !r) {
    std::fprintf(stderr, "bikesimctl trial run: %s\n", r.error().message.c_str());
    return kExitError;
  }
  std::fprintf(stderr, "bikesimctl trial run: %s: %llu cycles recorded, %llu lost, in %s\n",
               end_reason_.c_str(), static_cast<unsigned long long>(recorder_->stats().rows),
               static_cast<unsigned long long>(lost), o_.out.c_str());
  if (completed && lost > 0) return kExitSamplesLost;
  return exit_code_;
}

}  // namespace

int run_trial(CtlContext& ctx, const TrialOptions& opt) { return TrialSession(ctx, opt).run(); }

}  // namespace bikesim::ctl
