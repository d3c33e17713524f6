// Fuzz target: the control protocol's line parser (ipc/src/control_protocol.cpp), what the daemon runs on
// every line a client sends. Either a request comes out that is a known command (or status), or an error that
// is bounded and can be sent back as JSON. Lines longer than the server's limit are cut to it, as the server
// does.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bikesim/ipc/control_protocol.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view line(reinterpret_cast<const char*>(data), size);
  if (line.size() > bikesim::ipc::kMaxControlLineBytes)
    line = line.substr(0, bikesim::ipc::kMaxControlLineBytes);
  const bikesim::ipc::ControlLimits limits;
  const auto r = bikesim::ipc::parse_control_request(line, limits);
  if (r) {
    FUZZ_CHECK(r.value().is_status || r.value().command.kind != bikesim::ipc::CommandKind::kNone);
  } else {
    FUZZ_CHECK(!r.error().message.empty());
    FUZZ_CHECK(r.error().message.size() <= 2 * bikesim::ipc::kMaxControlLineBytes);
    const std::string reply = bikesim::ipc::error_response(r.error().message);
    FUZZ_CHECK(nlohmann::json::accept(reply));  // always a valid JSON reply, whatever bytes came in
  }
  return 0;
}
