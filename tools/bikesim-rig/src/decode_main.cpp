// bikesim-can-decode: decodes a `candump -L` log of this project's bus (one line per frame, or --summary
// counts). Exit status 0 when every line parsed, 1 when a line was malformed (named on stderr), 2 on bad
// arguments.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <map>

#include "bikesim/platform/version.hpp"
#include "bikesim/rig/can_config_file.hpp"
#include "bikesim/rig/candump_log.hpp"
#include "bikesim/tools/stdout_check.hpp"

int main(int argc, char** argv) {
  using namespace bikesim;
  CLI::App app{"bikesim-can-decode: decode a candump -L log (CANopen, this project's nodes)"};
  std::string path, config_path;
  bool summary = false;
  app.add_option("log", path, "candump -L file")->required();
  app.add_option("--config", config_path, "TOML file with a [rig.can] table (node ids)");
  app.add_flag("--summary", summary, "print counts per frame kind only");
  app.set_version_flag("--version", bikesim::platform::version_text("bikesim-can-decode"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0
                            : rig::kExitUsage;  // CLI11's own codes (106 for a missing option) are not ours
  }
  const auto loaded = rig::can_rig_config_for_tool(config_path, "bikesim-can-decode");
  if (!loaded) return rig::kExitBadConfig;
  can::CanRigConfig cfg = *loaded;
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bikesim-can-decode: %s: cannot open\n", path.c_str());
    return 2;
  }
  std::map<std::string, long> counts;
  std::string line;
  long n = 0, bad = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const rig::CandumpParse parsed = rig::parse_candump_line(line);
    if (!parsed) {
      std::fprintf(stderr, "%s:%ld: %s\n", path.c_str(), n, parsed.error().c_str());
      ++bad;
      continue;
    }
    const can::CanFrame& f = parsed.value().frame;
    const std::string& iface = parsed.value().interface;
    const std::string d = rig::describe_canopen_frame(f, cfg);
    if (summary) {
      ++counts[d.substr(0, d.find(' ', d.find(' ') + 1))];
    } else {
      std::printf("%.6f %s %s\n", static_cast<double>(f.timestamp_ns) / 1e9, iface.c_str(), d.c_str());
    }
  }
  if (summary) {
    for (const auto& [k, v] : counts) std::printf("%-28s %ld\n", k.c_str(), v);
    std::printf("lines %ld malformed %ld\n", n, bad);
  }
  return tools::finish_stdout("bikesim-can-decode", bad ? 1 : 0);  // a decode lost to a full disk is an error
}
