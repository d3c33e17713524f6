#pragma once
// Keeps the state ring findable after someone truncated its file (docs/design.md §13). Non-RT: called by the
// supervisor (the writer side) and by the control thread (the daemon's own status reader).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"

namespace bikesim::daemon {

// If the ring's file was truncated under the writer (the RT loop went on publishing into private zero pages),
// logs it and maps a new ring file (new generation) over the same memory. Logs each failure once and retries
// later.
void keep_ring(ipc::StateRingWriter& ring);

// The control socket's status: the daemon reads its own ring, and reattaches when the ring was truncated or
// recreated. Control thread only.
class OwnRingStatus {
 public:
  explicit OwnRingStatus(std::string path) : path_(std::move(path)) {}
  [[nodiscard]] nlohmann::json json();

 private:
  std::string path_;
  std::optional<ipc::StateRingReader> reader_;
};

}  // namespace bikesim::daemon
