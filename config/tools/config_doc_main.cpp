// bikesim-config-doc TEMPLATE OUT: writes docs/configuration.md from its template and the config schema.
// bikesim-config-doc --check TEMPLATE FILE: exit 0 when FILE is what the generator writes, else 1 and how to
// fix it.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "bikesim/config/config_doc.hpp"

namespace {

bool read_whole(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const bool check = argc == 4 && std::string(argv[1]) == "--check";
  if (argc != 3 && !check) {
    std::cerr << "usage: bikesim-config-doc TEMPLATE OUT | --check TEMPLATE FILE\n";
    return 2;
  }
  const std::string template_path = argv[check ? 2 : 1];
  const std::string out_path = argv[check ? 3 : 2];
  std::string text;
  if (!read_whole(template_path, text)) {
    std::cerr << "bikesim-config-doc: cannot read " << template_path << "\n";
    return 1;
  }
  const std::string doc = bikesim::config::generate_config_doc(text);
  if (check) {
    std::string current;
    if (read_whole(out_path, current) && current == doc) return 0;
    std::cerr << out_path << " is not what the config schema (config/src/schema_*.cpp) and " << template_path
              << " generate: edit those, not the generated file, then regenerate it with `make -C build/dev "
                 "config-doc` (or bikesim-config-doc TEMPLATE OUT) and commit it\n";
    return 1;
  }
  std::ofstream out(out_path, std::ios::binary);
  out << doc;
  if (!out.flush()) {
    std::cerr << "bikesim-config-doc: cannot write " << out_path << "\n";
    return 1;
  }
  return 0;
}
