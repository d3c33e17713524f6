# config: the typed TOML loader/validator (toml++) and the shipped config files (*.toml, dds-*.xml).
bikesim_add_library(bikesim_config
  SOURCES src/table_reader.cpp src/config.cpp src/rig_sections.cpp src/profiles.cpp src/daemon_paths.cpp
          src/protocol_file.cpp src/rig_id.cpp
  DEPS bikesim_core bikesim_sim bikesim_can tomlplusplus::tomlplusplus fmt::fmt)
