#include "bikesim/sim/torque_script.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include "bikesim/platform/input_file.hpp"

namespace bikesim::sim {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

TorqueScriptResult fail(std::string_view source, std::size_t line, std::size_t column,
                        const std::string& what) {
  TorqueScriptResult r;
  std::ostringstream os;
  os << source << ':' << line;
  if (column > 0) os << ':' << column;
  os << ": " << what;
  r.error = os.str();
  return r;
}

// Built with append: GCC 12 at -O3 reports a false -Wrestrict on `"'" + std::string(s) + "'"` (GCC bug
// 105651). Shortened (excerpt_for_message): a huge field is never echoed whole.
std::string quoted(std::string_view s) {
  std::string out;
  out.push_back('\'');
  out.append(platform::excerpt_for_message(s));
  out.push_back('\'');
  return out;
}

// The header row: where t_s and the torque column are.
struct Header {
  std::vector<std::string_view> names;
  std::size_t line = 0;
  std::size_t time_index = 0;
  std::size_t torque_index = 0;
};

// The torque column asked for: the configured one, else 'T_Nm' when the header has it, else 'T_delta_Nm'.
std::string_view wanted_torque_column(const std::vector<std::string_view>& names,
                                      std::string_view configured) {
  if (!configured.empty()) return configured;
  for (auto f : names) {
    if (f == "T_Nm") return "T_Nm";
  }
  return "T_delta_Nm";
}

// Finds t_s and the torque column in the header row; a failure names what is missing and what is allowed.
std::optional<TorqueScriptResult> read_header(Header& h, std::string_view want, std::string_view source) {
  bool have_time = false;
  bool have_torque = false;
  for (std::size_t i = 0; i < h.names.size(); ++i) {
    if (h.names[i] == "t_s") {
      h.time_index = i;
      have_time = true;
    }
    if (h.names[i] == want) {
      h.torque_index = i;
      have_torque = true;
    }
  }
  if (!have_time) {
    return fail(source, h.line, 0,
                "header has no time column 't_s'; allowed: a header row with 't_s' and a torque column");
  }
  if (have_torque) return std::nullopt;
  std::string names;
  for (auto f : h.names) {
    if (!names.empty()) names.push_back(',');
    names.append(f);
  }
  names = platform::excerpt_for_message(names, 200);
  return fail(
      source, h.line, 0,
      "header has no torque column " + quoted(want) + " (header: " + names +
          "); allowed: a column named as configured, or 'T_Nm' / 'T_delta_Nm' when none is configured");
}

// One data row into the script: every field a finite number, one per header column, t_s strictly increasing.
std::optional<TorqueScriptResult> read_row(const Header& h, const std::vector<std::string_view>& fields,
                                           std::size_t line_no, std::string_view source,
                                           TorqueScript& script) {
  if (fields.size() != h.names.size()) {
    return fail(source, line_no, 0,
                "row has " + std::to_string(fields.size()) + " fields, the header (line " +
                    std::to_string(h.line) + ") has " + std::to_string(h.names.size()) +
                    "; allowed: exactly one value per header column");
  }
  double t_s = 0.0;
  double torque_Nm = 0.0;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const std::string_view f = fields[k];
    double v = 0.0;
    const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
    if (f.empty() || res.ec != std::errc() || res.ptr != f.data() + f.size()) {
      return fail(source, line_no, k + 1,
                  "column " + quoted(h.names[k]) + ": " + quoted(f) +
                      " is not a number; allowed: a finite decimal number");
    }
    if (!std::isfinite(v)) {
      return fail(source, line_no, k + 1,
                  "column " + quoted(h.names[k]) + ": " + quoted(f) +
                      " is not finite; allowed: a finite decimal number");
    }
    if (k == h.time_index) t_s = v;
    if (k == h.torque_index) torque_Nm = v;
  }
  if (!script.t_s.empty() && !(t_s > script.t_s.back())) {
    std::ostringstream os;
    os.precision(17);
    os << "column 't_s': " << t_s << " does not increase (previous row: " << script.t_s.back()
       << "); allowed: strictly increasing times";
    return fail(source, line_no, h.time_index + 1, os.str());
  }
  script.t_s.push_back(t_s);
  script.torque_Nm.push_back(torque_Nm);
  return std::nullopt;
}

}  // namespace

TorqueScriptResult parse_torque_script(std::string_view text, std::string_view source,
                                       std::string_view column) {
  Header header;
  TorqueScript script;
  script.source = std::string(source);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  // A UTF-8 byte order mark (spreadsheet exports) is not part of the first column's name.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    auto fields = split(line);
    std::optional<TorqueScriptResult> failure;
    if (header.names.empty()) {
      header.names = std::move(fields);
      header.line = line_no;
      const std::string_view want = wanted_torque_column(header.names, column);
      failure = read_header(header, want, source);
      script.column = std::string(want);
    } else {
      failure = read_row(header, fields, line_no, source, script);
    }
    if (failure) return std::move(*failure);
  }
  if (header.names.empty())
    return fail(source, line_no, 0, "empty file; allowed: a header row 't_s,<torque column>' then data rows");
  if (script.t_s.empty())
    return fail(source, line_no, 0, "no data rows after the header; allowed: at least one row");
  TorqueScriptResult r;
  r.script = std::move(script);
  return r;
}

TorqueScriptResult load_torque_script(const std::string& path, std::string_view column) {
  platform::InputFileResult file = platform::read_input_file(path, kTorqueScriptMaxBytes, "torque script");
  if (!file.text) {
    TorqueScriptResult r;
    r.error = std::move(file.error);
    return r;
  }
  return parse_torque_script(*file.text, path, column);
}

}  // namespace bikesim::sim
