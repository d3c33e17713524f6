#pragma once
// The asynchronous stderr logger of a bikesim service: its own thread and a preallocated queue (the RT thread
// never logs). Under the journal: "<N>message"; on a terminal: "2026-12-15 14:00:00.123 info message"
// (coloured level).
#include <spdlog/logger.h>

#include <memory>
#include <string>

namespace bikesim::platform {

// Creates the logger, makes it spdlog's default and returns it. `level` is a spdlog level name ("info",
// "debug").
std::shared_ptr<spdlog::logger> setup_service_logging(const std::string& name, const std::string& level);

}  // namespace bikesim::platform
