#pragma once
// docs/configuration.md from its template (docs/configuration.md.in: the prose) and the schema (the key
// tables): every line `<!-- keys: TABLE -->` or `<!-- keys: TABLE | GROUP -->` becomes the table of that TOML
// table's keys (those of one group only, when given). Throws std::invalid_argument for a marker the schema
// cannot fill.
#include <string>
#include <string_view>

namespace bikesim::config {

[[nodiscard]] std::string generate_config_doc(std::string_view template_text);

}  // namespace bikesim::config
