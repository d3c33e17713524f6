#pragma once
// Logging to the systemd journal through stderr, as sd-daemon(3) describes: each line starts with its syslog
// priority in angle brackets ("<3>" error ... "<7>" debug) and carries no time stamp (journald adds one).
#include <spdlog/common.h>

#include <string>

namespace bikesim::platform {

// True when stderr is the journal: JOURNAL_STREAM ("DEVICE:INODE", systemd.exec(5)) names the file stderr is.
// Checking the device and inode, not only the variable, keeps a terminal of a child started from a service
// plain.
bool stderr_is_journal();

// sd-daemon priority of a log level: critical 2, error 3, warning 4, info 6, debug and trace 7.
int journal_priority(spdlog::level::level_enum level);

// One line to stderr before (or without) a logger: "<3>text" under the journal, "text" otherwise.
void print_error_line(const std::string& text);

}  // namespace bikesim::platform
