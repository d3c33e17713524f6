#include "bikesim/rig/candump_log.hpp"

#include <cstdio>
#include <cstdlib>

#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/cia402.hpp"
#include "bikesim/can/emcy.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/pdo.hpp"
#include "bikesim/can/sdo.hpp"
#include "bikesim/can/sdo_abort.hpp"

namespace bikesim::rig {

using namespace bikesim::can;

namespace {
int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

CandumpParse parse_candump_line(std::string_view line) {
  auto bad = [&](const char* what) {
    return CandumpParse::failure(
        std::string("candump line \"") + std::string(line) + "\": " + what +
        "; allowed: \"(SECONDS.MICROS) IFACE ID#HEXDATA\" with a 3-digit id and 0..8 data bytes, or ID#R");
  };
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' '))
    line.remove_suffix(1);
  if (line.size() < 2 || line[0] != '(') return bad("no timestamp");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return bad("unterminated timestamp");
  const std::string ts(line.substr(1, close - 1));
  char* end = nullptr;
  const double seconds = std::strtod(ts.c_str(), &end);
  if (ts.empty() || *end != '\0' || seconds < 0) return bad("timestamp is not a number of seconds");
  std::size_t p = close + 1;
  while (p < line.size() && line[p] == ' ') ++p;
  const std::size_t sp = line.find(' ', p);
  if (sp == std::string_view::npos) return bad("no interface");
  std::string interface(line.substr(p, sp - p));
  std::string_view frame = line.substr(sp + 1);
  const std::size_t hash = frame.find('#');
  if (hash != 3) return bad("not an 11-bit id of 3 hex digits before '#'");
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int h = hex(frame[i]);
    if (h < 0) return bad("id is not hexadecimal");
    id = id * 16 + static_cast<std::uint32_t>(h);
  }
  if (id > 0x7FF) return bad("id above 0x7FF");
  CanFrame f;
  f.id = id;
  f.timestamp_ns = static_cast<std::uint64_t>(seconds * 1e9 + 0.5);
  std::string_view data = frame.substr(4);
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    f.rtr = true;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8')
      f.dlc = static_cast<std::uint8_t>(data[1] - '0');
    return CandumpEntry{f, std::move(interface)};
  }
  if (data.size() % 2 != 0) return bad("odd number of hex digits in the data");
  if (data.size() > 16) return bad("more than 8 data bytes");
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex(data[i]), lo = hex(data[i + 1]);
    if (hi < 0 || lo < 0) return bad("data is not hexadecimal");
    f.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.dlc = static_cast<std::uint8_t>(data.size() / 2);
  return CandumpEntry{f, std::move(interface)};
}

std::string format_candump_line(const CanFrame& f, std::string_view interface) {
  char buf[96];
  int n = std::snprintf(buf, sizeof buf, "(%llu.%06llu) %.*s %03X#",
                        static_cast<unsigned long long>(f.timestamp_ns / 1'000'000'000ull),
                        static_cast<unsigned long long>((f.timestamp_ns / 1000) % 1'000'000ull),
                        static_cast<int>(interface.size()), interface.data(), f.id);
  if (f.rtr) {
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "R");
    return buf;
  }
  for (int i = 0; i < f.dlc && i < 8; ++i)
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "%02X", f.data[i]);
  return buf;
}

std::string describe_canopen_frame(const CanFrame& f, const CanRigConfig& cfg) {
  char buf[256];
  const std::uint8_t d = cfg.drive_node_id, s = cfg.sensor_node_id;
  auto who = [&](std::uint32_t node) -> std::string {
    if (node == d) return "drive";
    if (node == s) return "sensor";
    if (node == cfg.master_node_id) return "master";
    return "node " + std::to_string(node);
  };
  NmtCommand cmd{};
  std::uint8_t node = 0;
  NmtState st{};
  if (decode_nmt(f, cmd, node))
    return std::string("NMT ") + nmt_command_name(cmd) + " -> " + (node ? who(node) : "all");
  if (f.id == kCobSync) return f.dlc <= 1 ? "SYNC" : "SYNC with unexpected length " + std::to_string(f.dlc);
  if (decode_heartbeat(f, node, st)) return "heartbeat " + who(node) + " " + nmt_state_name(st);
  EmcyMessage m;
  if (decode_emcy(f, m)) {
    std::snprintf(buf, sizeof buf, "EMCY %s 0x%04X %s register 0x%02X", who(m.node_id).c_str(), m.error_code,
                  emcy_error_code_name(m.error_code), m.error_register);
    return buf;
  }
  std::int64_t v[2];
  auto pdo = [&](const char* name, const PdoEntry& a, const PdoEntry& b, const char* na, const char* nb,
                 bool hex_first = false) -> std::string {
    PdoMapping map;
    map.add(a);
    map.add(b);
    if (!pdo_decode(map, f, v)) return std::string(name) + " with wrong length " + std::to_string(f.dlc);
    if (hex_first) {
      std::snprintf(buf, sizeof buf, "%s %s=0x%04llX %s=%lld", name, na,
                    static_cast<unsigned long long>(v[0]), nb, static_cast<long long>(v[1]));
    } else {
      std::snprintf(buf, sizeof buf, "%s %s=%lld %s=%lld", name, na, static_cast<long long>(v[0]), nb,
                    static_cast<long long>(v[1]));
    }
    return buf;
  };
  if (f.id == rpdo_cob(1, d))
    return pdo("RPDO1 drive", {0x6040, 0, 16, false}, {0x60FF, 0, 32, true}, "controlword", "target_velocity",
               true);
  if (f.id == tpdo_cob(1, d)) {
    std::string r =
        pdo("TPDO1 drive", {0x6041, 0, 16, false}, {0x6064, 0, 32, true}, "statusword", "position", true);
    if (f.dlc == 6)
      r += std::string(" (") + cia402_state_name(decode_statusword(static_cast<std::uint16_t>(v[0]))) + ")";
    return r;
  }
  if (f.id == tpdo_cob(2, d))
    return pdo("TPDO2 drive", {0x606C, 0, 32, true}, {0x6077, 0, 16, true}, "velocity", "torque");
  if (f.id == tpdo_cob(1, s))
    return pdo("TPDO1 sensor", {0, 0, 16, true}, {0, 0, 32, true}, "steer_torque_counts", "wheel_counts");
  const bool to_server = f.id > kCobSdoRxBase && f.id <= kCobSdoRxBase + kMaxNodeId;
  const bool to_client = f.id > kCobSdoTxBase && f.id <= kCobSdoTxBase + kMaxNodeId;
  if ((to_server || to_client) && f.dlc == 8) {
    const std::uint32_t n = f.id - (to_server ? kCobSdoRxBase : kCobSdoTxBase);
    const std::string dir = to_server ? "master -> " + who(n) : who(n) + " -> master";
    const std::uint8_t cs = sdo::command_specifier(f);
    if (cs == sdo::kCsAbort) {
      std::snprintf(buf, sizeof buf, "SDO %s abort 0x%04X:%02X 0x%08X %s", dir.c_str(), sdo::frame_index(f),
                    sdo::frame_sub(f), sdo::frame_u32(f), sdo_abort_name(sdo::frame_u32(f)));
    } else {
      std::snprintf(buf, sizeof buf, "SDO %s cs=%u 0x%04X:%02X data=0x%08X", dir.c_str(), cs,
                    sdo::frame_index(f), sdo::frame_sub(f), sdo::frame_u32(f));
    }
    return buf;
  }
  std::snprintf(buf, sizeof buf, "unknown frame 0x%03X dlc %u", f.id, f.dlc);
  return buf;
}

}  // namespace bikesim::rig
