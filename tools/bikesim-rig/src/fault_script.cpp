#include "bikesim/rig/fault_script.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bikesim::rig {
namespace {
constexpr const char* kAllowed =
    "AT_MS followed by one of: drop-tpdo MS | wrong-dlc MS | stop-sensor | emcy CODE [REGISTER] | "
    "sdo-abort INDEX CODE | stall-heartbeat MS | reboot";

bool to_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    const unsigned long v = std::strtoul(s.c_str(), &end, 16);
    out = static_cast<double>(v);
  } else {
    out = std::strtod(s.c_str(), &end);
  }
  return errno == 0 && end && *end == '\0' && std::isfinite(out);
}
}  // namespace

const char* fault_action_name(FaultAction a) {
  switch (a) {
    case FaultAction::kDropTpdo: return "drop-tpdo";
    case FaultAction::kWrongDlc: return "wrong-dlc";
    case FaultAction::kStopSensor: return "stop-sensor";
    case FaultAction::kEmcy: return "emcy";
    case FaultAction::kSdoAbort: return "sdo-abort";
    case FaultAction::kStallHeartbeat: return "stall-heartbeat";
    case FaultAction::kReboot: return "reboot";
  }
  return "?";
}

std::optional<FaultEvent> parse_fault_line(std::string_view line, std::string& error) {
  std::istringstream in{std::string(line)};
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  auto bad = [&](const std::string& what) -> std::optional<FaultEvent> {
    error = "fault \"" + std::string(line) + "\": " + what + "; allowed: " + kAllowed;
    return std::nullopt;
  };
  if (w.size() < 2) return bad("too few words");
  FaultEvent e;
  if (!to_number(w[0], e.at_ms) || e.at_ms < 0) return bad("AT_MS '" + w[0] + "' is not a time >= 0");
  const std::string& a = w[1];
  auto need = [&](std::size_t n) { return w.size() == n; };
  double v = 0, v2 = 0;
  if (a == "drop-tpdo" || a == "wrong-dlc" || a == "stall-heartbeat") {
    if (!need(3) || !to_number(w[2], v) || v <= 0) return bad(a + " needs one duration in ms > 0");
    e.action = a == "drop-tpdo"   ? FaultAction::kDropTpdo
               : a == "wrong-dlc" ? FaultAction::kWrongDlc
                                  : FaultAction::kStallHeartbeat;
    e.duration_ms = v;
  } else if (a == "stop-sensor" || a == "reboot") {
    if (!need(2)) return bad(a + " takes no arguments");
    e.action = a == "reboot" ? FaultAction::kReboot : FaultAction::kStopSensor;
  } else if (a == "emcy") {
    if ((!need(3) && !need(4)) || !to_number(w[2], v) || v < 1 || v > 0xFFFF) {
      return bad("emcy needs an error code 0x0001..0xFFFF");
    }
    e.action = FaultAction::kEmcy;
    e.code = static_cast<std::uint32_t>(v);
    e.arg = 0x01;
    if (need(4)) {
      if (!to_number(w[3], v2) || v2 < 0 || v2 > 0xFF) return bad("emcy REGISTER must be 0x00..0xFF");
      e.arg = static_cast<std::uint32_t>(v2);
    }
  } else if (a == "sdo-abort") {
    if (!need(4) || !to_number(w[2], v) || v < 0 || v > 0xFFFF || !to_number(w[3], v2) || v2 < 1 ||
        v2 > 0xFFFFFFFF) {
      return bad("sdo-abort needs INDEX 0x0000..0xFFFF and CODE 0x00000001..0xFFFFFFFF");
    }
    e.action = FaultAction::kSdoAbort;
    e.arg = static_cast<std::uint32_t>(v);
    e.code = static_cast<std::uint32_t>(v2);
  } else {
    return bad("unknown action '" + a + "'");
  }
  return e;
}

std::optional<std::vector<FaultEvent>> parse_fault_script(std::string_view text, std::string_view source,
                                                          std::string& error) {
  std::vector<FaultEvent> out;
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    ++line_no;
    pos = end + 1;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') {
      if (end == text.size()) break;
      continue;
    }
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    std::string e;
    auto ev = parse_fault_line(line.substr(first), e);
    if (!ev) {
      error = std::string(source) + ":" + std::to_string(line_no) + ": " + e;
      return std::nullopt;
    }
    out.push_back(*ev);
    if (end == text.size()) break;
  }
  return out;
}

}  // namespace bikesim::rig
