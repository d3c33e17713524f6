#include "bikesim/ipc/run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <filesystem>

#include "bikesim/core/rig_health_names.hpp"
#include "bikesim/core/run_state.hpp"
#include "posix_util.hpp"

namespace bikesim::ipc {

namespace fs = std::filesystem;

namespace {

std::string shortest(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// Writes `text` to `path` (O_EXCL unless overwrite) completely.
Result<void> write_file(const std::string& path, const std::string& text, bool overwrite) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (overwrite ? O_TRUNC : O_EXCL), 0644);
  if (fd < 0) {
    if (errno == EEXIST)
      return Error{ErrorCode::kExists, path + " exists; it is never overwritten (use --force)"};
    return Error{ErrorCode::kIo, detail::errno_message("cannot create", path, errno)};
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      return Error{ErrorCode::kIo, detail::errno_message("cannot write", path, err)};
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) return Error{ErrorCode::kIo, detail::errno_message("cannot close", path, errno)};
  return {};
}

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void EventTracker::observe(const core::CycleRecord& r, std::vector<RunEvent>& out) {
  const auto state_name = [](std::uint64_t s) {
    return std::string(core::to_string(static_cast<core::RunState>(s)));
  };
  if (first_ || r.state != state_) {
    out.push_back(
        {r.cycle, r.t_s, "state", state_name(r.state), first_ ? "initial" : "from=" + state_name(state_)});
  }
  if ((first_ && r.fault_code != 0) || (!first_ && r.fault_code != fault_)) {
    out.push_back({r.cycle, r.t_s, "fault",
                   std::string(core::to_string(static_cast<core::FaultCode>(r.fault_code))),
                   fmt::format("fault_code={}", r.fault_code)});
  }
  if ((first_ && r.rig_health != 0) || (!first_ && r.rig_health != health_)) {
    out.push_back({r.cycle, r.t_s, "rig_health", core::rig_health_names(r.rig_health),
                   fmt::format("rig_health={}", r.rig_health)});
  }
  first_ = false;
  state_ = r.state;
  fault_ = r.fault_code;
  health_ = r.rig_health;
}

Result<RunFolder> RunFolder::create(const std::string& dir, bool overwrite) {
  std::error_code ec;
  if (dir.empty()) return Error{ErrorCode::kInvalidArgument, "the run folder needs a name (--out DIR)"};
  if (fs::exists(dir, ec) && !overwrite) {
    return Error{
        ErrorCode::kExists,
        dir + " exists; a run folder is never overwritten (choose a new --out, or --force to replace it)"};
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    return Error{ErrorCode::kIo, fmt::format("cannot create the run folder {}: {}", dir,
                                             ec ? ec.message() : "it exists and is not a folder")};
  }
  RunFolder f;
  f.dir_ = dir;
  f.overwrite_ = overwrite;
  if (auto r = f.cycles_.open((fs::path(dir) / kCycles).string(), CsvOpenOptions{overwrite}); !r)
    return r.error();
  return f;
}

Result<void> RunFolder::write_events() {
  std::stable_sort(events_.begin(), events_.end(),
                   [](const RunEvent& a, const RunEvent& b) { return a.cycle < b.cycle; });
  std::string text = events_header() + "\n";
  for (const RunEvent& e : events_) {
    text += fmt::format("{},{},{},{},{}\n", e.cycle, shortest(e.t_s), csv_field(e.kind), csv_field(e.name),
                        csv_field(e.detail));
  }
  return write_file((fs::path(dir_) / kEvents).string(), text, overwrite_);
}

Result<void> RunFolder::write_run_json(const nlohmann::json& run) {
  const std::string path = (fs::path(dir_) / kRun).string();
  const std::string tmp = path + ".tmp";
  if (auto r = write_file(tmp, run.dump(1) + "\n", true); !r) return r;
  if (!overwrite_ && fs::exists(path) && !written_json_) {
    ::unlink(tmp.c_str());
    return Error{ErrorCode::kExists, path + " exists; it is never overwritten (use --force)"};
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return Error{ErrorCode::kIo, detail::errno_message("cannot rename to", path, errno)};
  }
  written_json_ = true;
  return {};
}

}  // namespace bikesim::ipc
