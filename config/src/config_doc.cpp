#include "bikesim/config/config_doc.hpp"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

#include "bikesim/config/config.hpp"
#include "bikesim/config/schema.hpp"

namespace bikesim::config {

namespace {

constexpr std::string_view kMarkerBegin = "<!-- keys: ";
constexpr std::string_view kMarkerEnd = " -->";

std::string type_text(const Key& k) {
  switch (k.type) {
    case KeyType::kNumber: return "number";
    case KeyType::kInteger: return "integer";
    case KeyType::kBoolean: return "bool";
    case KeyType::kString: return "string";
    case KeyType::kChoice: return "choice";
    case KeyType::kNumbers: break;
  }
  return k.int_max > 0 ? fmt::format("array of {} numbers", k.int_max) : "array of numbers";
}

std::string default_text(const Key& k, const Config& defaults) {
  std::string shown =
      k.notes.shown_default.empty() ? "`" + k.show(k, defaults) + "`" : std::string(k.notes.shown_default);
  if (!k.notes.default_note.empty()) shown += " " + std::string(k.notes.default_note);
  return shown;
}

std::string key_table(std::string_view path, std::string_view group) {
  const Config defaults{};
  std::string out =
      "| key | type | unit | default | allowed | what it does, and why you would change it |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  std::size_t rows = 0;
  for (const Key& k : keys_of(path)) {
    if (!group.empty() && k.notes.group != group) continue;
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.name, type_text(k),
                       k.unit.empty() ? "–" : k.unit, default_text(k, defaults), allowed_text(k), k.doc);
    ++rows;
  }
  if (rows == 0) throw std::invalid_argument(fmt::format("no keys for the marker [{}] {}", path, group));
  return out;
}

}  // namespace

std::string generate_config_doc(std::string_view template_text) {
  std::istringstream in{std::string(template_text)};
  std::string out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with(kMarkerBegin) && line.ends_with(kMarkerEnd)) {
      std::string spec =
          line.substr(kMarkerBegin.size(), line.size() - kMarkerBegin.size() - kMarkerEnd.size());
      std::string group;
      if (const auto bar = spec.find(" | "); bar != std::string::npos) {
        group = spec.substr(bar + 3);
        spec.resize(bar);
      }
      out += key_table(spec == "top level" ? "" : spec, group);
    } else {
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace bikesim::config
