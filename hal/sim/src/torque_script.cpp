#include "bikesim/sim/torque_script.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "bikesim/sim/input_file.hpp"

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
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

TorqueScriptResult fail(std::string_view source, std::size_t line, std::size_t column, const std::string& what) {
  TorqueScriptResult r;
  std::ostringstream os;
  os << source << ':' << line;
  if (column > 0) os << ':' << column;
  os << ": " << what;
  r.error = os.str();
  return r;
}

// Built with append: GCC 12 at -O3 reports a false -Wrestrict on `"'" + std::string(s) + "'"` (GCC bug 105651).
// Shortened (excerpt_for_message): a huge field is never echoed whole.
std::string quoted(std::string_view s) {
  std::string out;
  out.push_back('\'');
  out.append(excerpt_for_message(s));
  out.push_back('\'');
  return out;
}

}  // namespace

TorqueScriptResult parse_torque_script(std::string_view text, std::string_view source, std::string_view column) {
  std::vector<std::string_view> header;
  std::size_t header_line = 0;
  std::size_t time_index = 0;
  std::size_t torque_index = 0;
  TorqueScript script;
  script.source = std::string(source);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  // A UTF-8 byte order mark (spreadsheet exports) is not part of the first column's name.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split(line);
    if (header.empty()) {
      header = fields;
      header_line = line_no;
      bool have_time = false;
      bool have_torque = false;
      std::string_view want = column;
      if (want.empty()) {
        want = "T_delta_Nm";
        for (auto f : header) {
          if (f == "T_Nm") want = "T_Nm";
        }
      }
      for (std::size_t i = 0; i < header.size(); ++i) {
        if (header[i] == "t_s") {
          time_index = i;
          have_time = true;
        }
        if (header[i] == want) {
          torque_index = i;
          have_torque = true;
        }
      }
      if (!have_time) return fail(source, line_no, 0, "header has no time column 't_s'; allowed: a header row with 't_s' and a torque column");
      if (!have_torque) {
        std::string names;
        for (auto f : header) {
          if (!names.empty()) names.push_back(',');
          names.append(f);
        }
        names = excerpt_for_message(names, 200);
        return fail(source, line_no, 0,
                    "header has no torque column " + quoted(want) + " (header: " + names +
                        "); allowed: a column named as configured, or 'T_Nm' / 'T_delta_Nm' when none is configured");
      }
      script.column = std::string(want);
      continue;
    }
    if (fields.size() != header.size()) {
      return fail(source, line_no, 0,
                  "row has " + std::to_string(fields.size()) + " fields, the header (line " + std::to_string(header_line) +
                      ") has " + std::to_string(header.size()) + "; allowed: exactly one value per header column");
    }
    double values[2] = {0.0, 0.0};
    const std::size_t indices[2] = {time_index, torque_index};
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string_view f = fields[k];
      double v = 0.0;
      const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || res.ec != std::errc() || res.ptr != f.data() + f.size()) {
        return fail(source, line_no, k + 1,
                    "column " + quoted(header[k]) + ": " + quoted(f) + " is not a number; allowed: a finite decimal number");
      }
      if (!std::isfinite(v)) {
        return fail(source, line_no, k + 1, "column " + quoted(header[k]) + ": " + quoted(f) + " is not finite; allowed: a finite decimal number");
      }
      for (int which = 0; which < 2; ++which) {
        if (k == indices[which]) values[which] = v;
      }
    }
    if (!script.t_s.empty() && !(values[0] > script.t_s.back())) {
      std::ostringstream os;
      os.precision(17);
      os << "column 't_s': " << values[0] << " does not increase (previous row: " << script.t_s.back()
         << "); allowed: strictly increasing times";
      return fail(source, line_no, time_index + 1, os.str());
    }
    script.t_s.push_back(values[0]);
    script.torque_Nm.push_back(values[1]);
  }
  if (header.empty()) return fail(source, line_no, 0, "empty file; allowed: a header row 't_s,<torque column>' then data rows");
  if (script.t_s.empty()) return fail(source, line_no, 0, "no data rows after the header; allowed: at least one row");
  TorqueScriptResult r;
  r.script = std::move(script);
  return r;
}

TorqueScriptResult load_torque_script(const std::string& path, std::string_view column) {
  InputFileResult file = read_input_file(path, kTorqueScriptMaxBytes, "torque script");
  if (!file.text) {
    TorqueScriptResult r;
    r.error = std::move(file.error);
    return r;
  }
  return parse_torque_script(*file.text, path, column);
}

}  // namespace bikesim::sim
