#include "bikesim/ipc/control_protocol.hpp"

#include <fmt/format.h>

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <optional>

#include "bikesim/core/rig_health_names.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/platform/input_file.hpp"

using bikesim::core::kDegPerRad;
using bikesim::core::kRadPerDeg;

namespace bikesim::ipc {

namespace {

using nlohmann::json;

Error invalid(std::string message) { return Error{ErrorCode::kInvalidArgument, std::move(message)}; }

// Fields every command may carry (docs/design.md §14); status takes only "id".
constexpr std::string_view kCommonFields[] = {"id", "deadline_ns", "at_cycle"};

bool is_common(std::string_view key, bool status) {
  if (status) return key == "id";
  for (auto f : kCommonFields) {
    if (key == f) return true;
  }
  return false;
}

// Every key of `request` other than "cmd" and the common fields must be in `allowed`.
Result<void> only_fields(const json& request, std::string_view cmd,
                         std::initializer_list<std::string_view> allowed) {
  const bool status = cmd == "status";
  for (const auto& [key, value] : request.items()) {
    if (key == "cmd" || is_common(key, status)) continue;
    bool ok = false;
    for (auto a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      for (auto f : kCommonFields) {
        if (!status || f == "id") list += (list.empty() ? "" : ", ") + std::string(f);
      }
      return invalid(fmt::format("unknown field \"{}\" for {} (allowed: {})", key, cmd, list));
    }
  }
  return {};
}

// An optional unsigned integer field in [lo, hi] (JSON numbers are doubles to many clients: 2^53 at most).
Result<std::optional<std::uint64_t>> optional_count(const json& request, const char* field, std::uint64_t lo,
                                                    std::uint64_t hi) {
  const auto it = request.find(field);
  if (it == request.end()) return std::optional<std::uint64_t>{};
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() < lo || it->get<std::uint64_t>() > hi) {
    return invalid(fmt::format("\"{}\" = {} must be an integer in [{}, {}]", field,
                               platform::utf8_prefix(it->dump(), 64), lo, hi));
  }
  return std::optional<std::uint64_t>{it->get<std::uint64_t>()};
}

// "id" (echoed in the reply), "deadline_ns" and "at_cycle".
Result<void> parse_common(const json& request, ControlRequest& out) {
  if (const auto it = request.find("id"); it != request.end()) {
    const bool ok =
        it->is_number_integer() || (it->is_string() && it->get_ref<const std::string&>().size() <= 64);
    if (!ok)
      return invalid("\"id\" must be an integer or a string of at most 64 bytes (it is echoed in the reply)");
    out.id = *it;
  }
  constexpr std::uint64_t kMaxJsonInteger = std::uint64_t{1} << 53;
  auto deadline = optional_count(request, "deadline_ns", 1, kMaxJsonInteger);
  if (!deadline) return deadline.error();
  if (deadline.value()) out.command.deadline_ns = *deadline.value();
  auto at = optional_count(request, "at_cycle", 0, kMaxJsonInteger);
  if (!at) return at.error();
  if (at.value()) {
    out.command.has_at_cycle = true;
    out.command.at_cycle = *at.value();
  }
  return {};
}

// A required finite number in [lo, hi].
Result<double> number_in(const json& request, std::string_view cmd, const char* field, double lo, double hi,
                         bool required = true) {
  const auto it = request.find(field);
  if (it == request.end()) {
    if (!required) return 0.0;
    return invalid(fmt::format("{} needs \"{}\" (a number in [{}, {}])", cmd, field, lo, hi));
  }
  if (!it->is_number()) return invalid(fmt::format("\"{}\" must be a number in [{}, {}]", field, lo, hi));
  const double v = it->get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    return invalid(fmt::format("\"{}\" = {} is out of range [{}, {}]", field, it->dump(), lo, hi));
  }
  return v;
}

}  // namespace

std::string error_response(std::string_view message) {
  // Invalid UTF-8 in a message (bytes a client sent) becomes U+FFFD instead of throwing.
  return json{{"ok", false}, {"error", std::string(message)}}.dump(-1, ' ', false,
                                                                   json::error_handler_t::replace);
}

nlohmann::json outcome_response(CommandKind kind, const CommandOutcome& o, const nlohmann::json& id) {
  const bool rejected = o.kind == OutcomeKind::kRejected;
  json j{{"ok", !rejected},
         {"cmd", std::string(to_string(kind))},
         {"seq", o.seq},
         {"outcome", std::string(to_string(o.kind))},
         {"cycle", o.cycle}};
  if (rejected) {
    j["reason_code"] = std::string(reason_name(o.reason));
    j["error"] = std::string(to_string(o.reason));
  }
  if (!id.is_null()) j["id"] = id;
  return j;
}

namespace {

Result<ControlRequest> parse_command(const json& request, const ControlLimits& limits);

}  // namespace

Result<ControlRequest> parse_control_request(std::string_view line, const ControlLimits& limits) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() > kMaxControlLineBytes) {
    return invalid(
        fmt::format("request line is {} bytes, the limit is {}", line.size(), kMaxControlLineBytes));
  }
  json request = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (request.is_discarded()) {
    return invalid("malformed JSON: expected one object per line, e.g. {\"cmd\":\"status\"}");
  }
  if (!request.is_object()) return invalid("the request must be a JSON object, e.g. {\"cmd\":\"status\"}");
  const auto cmd_it = request.find("cmd");
  if (cmd_it == request.end() || !cmd_it->is_string()) {
    return invalid(
        "missing string field \"cmd\" (one of: status, set_speed, reset, pause, resume, perturb, "
        "clear_fault, shutdown)");
  }
  auto parsed = parse_command(request, limits);
  if (!parsed) return parsed.error();
  if (auto r = parse_common(request, parsed.value()); !r) return r.error();
  return parsed;
}

namespace {

// reset [x0_deg]: the state to restart from, in degrees (converted to radians).
Result<ControlRequest> parse_reset(const json& request, const ControlLimits& limits) {
  if (auto r = only_fields(request, "reset", {"x0_deg"}); !r) return r.error();
  ControlRequest out;
  ControlCommand& c = out.command;
  c.kind = CommandKind::kReset;
  const auto it = request.find("x0_deg");
  if (it == request.end()) return out;
  const char* shape =
      "\"x0_deg\" must be an array of 4 numbers [phi_deg, delta_deg, phidot_degps, deltadot_degps]";
  if (!it->is_array() || it->size() != 4) return invalid(shape);
  static constexpr const char* kNames[4] = {"phi_deg", "delta_deg", "phidot_degps", "deltadot_degps"};
  for (std::size_t i = 0; i < 4; ++i) {
    const json& e = (*it)[i];
    const double limit = i < 2 ? limits.max_reset_angle_deg : limits.max_reset_rate_degps;
    if (!e.is_number()) return invalid(shape);
    const double v = e.get<double>();
    if (!std::isfinite(v) || std::fabs(v) > limit) {
      return invalid(fmt::format("\"x0_deg\"[{}] ({}) = {} is out of range [{}, {}]", i, kNames[i], e.dump(),
                                 -limit, limit));
    }
    c.x0[i] = v * kRadPerDeg;
  }
  c.has_x0 = true;
  return out;
}

// perturb kind amplitude_Nm duration_s [shape]
Result<ControlRequest> parse_perturb(const json& request, const ControlLimits& limits) {
  const std::string_view cmd = "perturb";
  if (auto r = only_fields(request, cmd, {"kind", "amplitude_Nm", "duration_s", "shape"}); !r)
    return r.error();
  const auto kind_it = request.find("kind");
  if (kind_it == request.end() || !kind_it->is_string() ||
      (kind_it->get<std::string>() != "roll" && kind_it->get<std::string>() != "steer")) {
    return invalid("perturb needs \"kind\": \"roll\" (roll-torque pulse) or \"steer\" (steer-torque pulse)");
  }
  const bool roll = kind_it->get<std::string>() == "roll";
  const double max_amp = roll ? limits.max_roll_perturbation_Nm : limits.max_steer_perturbation_Nm;
  auto amp = number_in(request, cmd, "amplitude_Nm", -max_amp, max_amp);
  if (!amp) return amp.error();
  auto dur = number_in(request, cmd, "duration_s", 0.0, limits.max_perturbation_duration_s);
  if (!dur) return dur.error();
  if (dur.value() <= 0.0) {
    return invalid(fmt::format("\"duration_s\" must be > 0 and <= {}", limits.max_perturbation_duration_s));
  }
  ControlRequest out;
  ControlCommand& c = out.command;
  if (const auto it = request.find("shape"); it != request.end()) {
    const auto shape = it->is_string() ? core::pulse_shape_from(it->get<std::string>()) : std::nullopt;
    if (!shape) return invalid("\"shape\" must be \"rectangular\" or \"half-sine\"");
    c.perturb_shape = *shape;
  }
  c.kind = CommandKind::kPerturb;
  c.perturb_axis = roll ? PerturbAxis::kRoll : PerturbAxis::kSteer;
  c.amplitude_Nm = amp.value();
  c.duration_s = dur.value();
  return out;
}

// The command's own fields (the common ones are parse_common's).
Result<ControlRequest> parse_command(const json& request, const ControlLimits& limits) {
  const std::string cmd = request.at("cmd").get<std::string>();
  ControlRequest out;
  auto no_params = [&](CommandKind kind) -> Result<ControlRequest> {
    if (auto r = only_fields(request, cmd, {}); !r) return r.error();
    out.command.kind = kind;
    return out;
  };
  if (cmd == "status") {
    if (auto r = only_fields(request, cmd, {}); !r) return r.error();
    out.is_status = true;
    return out;
  }
  if (cmd == "pause") return no_params(CommandKind::kPause);
  if (cmd == "resume") return no_params(CommandKind::kResume);
  if (cmd == "clear_fault") return no_params(CommandKind::kClearFault);
  if (cmd == "shutdown") return no_params(CommandKind::kShutdown);
  if (cmd == "set_speed") {
    if (auto r = only_fields(request, cmd, {"speed_mps"}); !r) return r.error();
    auto v = number_in(request, cmd, "speed_mps", limits.min_speed_mps, limits.max_speed_mps);
    if (!v) return v.error();
    out.command.kind = CommandKind::kSetSpeed;
    out.command.speed_mps = v.value();
    return out;
  }
  if (cmd == "cancel") {
    if (auto r = only_fields(request, cmd, {"seq"}); !r) return r.error();
    const auto it = request.find("seq");
    if (it == request.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() == 0) {
      return invalid("cancel needs \"seq\": the seq (an integer >= 1) of a command scheduled with at_cycle");
    }
    out.command.kind = CommandKind::kCancel;
    out.command.cancel_seq = it->get<std::uint64_t>();
    return out;
  }
  if (cmd == "reset") return parse_reset(request, limits);
  if (cmd == "perturb") return parse_perturb(request, limits);
  return invalid(
      fmt::format("unknown command \"{}\" (known: status, set_speed, reset, pause, resume, perturb, "
                  "clear_fault, shutdown, cancel)",
                  platform::utf8_prefix(cmd, 64)));
}

// The degrees of x0 that the parser turns back into exactly these radians, as a person writes them where that
// exists: rad / kRadPerDeg alone gives 29.999999999999996 for 30 (which a limit of 30 would then refuse).
double degrees_for_json(double rad) {
  const double deg = rad / kRadPerDeg;
  const double rounded = std::round(deg * 1e9) / 1e9;
  return rounded * kRadPerDeg == rad ? rounded : deg;
}

}  // namespace

nlohmann::json command_to_json(const ControlCommand& c) {
  json j{{"cmd", std::string(to_string(c.kind))}};
  switch (c.kind) {
    case CommandKind::kSetSpeed: j["speed_mps"] = c.speed_mps; break;
    case CommandKind::kReset:
      if (c.has_x0) {
        j["x0_deg"] = {degrees_for_json(c.x0[0]), degrees_for_json(c.x0[1]), degrees_for_json(c.x0[2]),
                       degrees_for_json(c.x0[3])};
      }
      break;
    case CommandKind::kPerturb:
      j["kind"] = c.perturb_axis == PerturbAxis::kRoll ? "roll" : "steer";
      j["amplitude_Nm"] = c.amplitude_Nm;
      j["duration_s"] = c.duration_s;
      j["shape"] = std::string(core::to_string(c.perturb_shape));
      break;
    case CommandKind::kCancel: j["seq"] = c.cancel_seq; break;
    default: break;
  }
  if (c.has_at_cycle) j["at_cycle"] = c.at_cycle;
  if (c.deadline_ns != 0) j["deadline_ns"] = c.deadline_ns;
  return j;
}

std::uint64_t latency_sample_count(const core::LoopCounters& counters) {
  std::uint64_t total = 0;
  for (auto n : counters.latency_histogram_us) total += n;
  return total;
}

double latency_percentile_us(const core::LoopCounters& counters, double q) {
  const std::uint64_t total = latency_sample_count(counters);
  if (total == 0) return 0.0;
  const double target = std::max(1.0, std::ceil(q * static_cast<double>(total)));
  std::uint64_t cumulative = 0;
  for (std::size_t b = 0; b < core::kLatencyHistogramBins; ++b) {
    cumulative += counters.latency_histogram_us[b];
    if (static_cast<double>(cumulative) >= target) return static_cast<double>(b + 1);
  }
  return static_cast<double>(core::kLatencyHistogramBins);
}

nlohmann::json status_json(const core::CycleRecord& r, const core::LoopCounters& counters,
                           const StatusContext& ctx) {
  json j;
  const auto state = static_cast<core::RunState>(r.state);
  j["state"] = ctx.has_sample ? std::string(core::to_string(state)) : std::string("NO DATA");
  j["state_code"] = r.state;
  j["cycle"] = r.cycle;
  j["t_s"] = r.t_s;
  j["speed_mps"] = r.v_mps;
  j["roll_deg"] = r.phi_rad * kDegPerRad;
  j["steer_deg"] = r.delta_rad * kDegPerRad;
  j["roll_rate_degps"] = r.phidot_radps * kDegPerRad;
  j["steer_rate_degps"] = r.deltadot_radps * kDegPerRad;
  j["steer_measured_deg"] = r.delta_meas_rad * kDegPerRad;
  j["T_delta_Nm"] = r.T_delta_Nm;
  j["T_sensor_Nm"] = r.T_sensor_Nm;
  j["fault_code"] = r.fault_code;
  j["fault"] = std::string(core::to_string(static_cast<core::FaultCode>(r.fault_code)));  // docs/codes.md
  j["rig_health"] = r.rig_health;
  j["rig_health_names"] = core::rig_health_names(r.rig_health);
  j["command_ack"] = r.command_ack;
  const double uptime_s = counters.start_realtime_ns != 0 && ctx.now_realtime_ns > counters.start_realtime_ns
                              ? static_cast<double>(ctx.now_realtime_ns - counters.start_realtime_ns) * 1e-9
                              : 0.0;
  j["loop"] = {
      {"cycles", counters.cycles},
      {"overruns", counters.overruns},
      {"overrun_events", counters.overrun_events},
      {"latency_us",
       {{"p50", latency_percentile_us(counters, 0.50)},
        {"p99", latency_percentile_us(counters, 0.99)},
        {"max", static_cast<double>(counters.max_latency_ns) * 1e-3},
        {"samples", latency_sample_count(counters)}}},
      {"max_compute_us", static_cast<double>(counters.max_compute_ns) * 1e-3},
      {"uptime_s", uptime_s},
      {"period_ns", ctx.period_ns},
  };
  j["ring"] = {{"generation", ctx.generation},
               {"writer_pid", ctx.writer_pid},
               {"heartbeat_age_ms", static_cast<double>(ctx.heartbeat_age_ns) * 1e-6},
               {"published", ctx.published}};
  return j;
}

}  // namespace bikesim::ipc
