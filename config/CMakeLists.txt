# config: the typed TOML loader/validator (toml++), its schema (every key described once: src/schema_*.cpp), and the
# shipped config files (*.toml, dds-*.xml). It fills the rigs' plain structs of rig/ and includes no hal header.
add_subdirectory(rig)
bikesim_add_library(bikesim_config
  SOURCES src/table_reader.cpp src/config.cpp src/rig_sections.cpp src/profiles.cpp src/daemon_paths.cpp
          src/protocol_file.cpp src/rig_id.cpp src/schema.cpp src/schema_daemon.cpp src/schema_virtual_rig.cpp
          src/schema_can_rig.cpp src/config_doc.cpp
  DEPS bikesim_core bikesim_rig_config bikesim_platform tomlplusplus::tomlplusplus fmt::fmt)

# docs/configuration.md is generated from the schema and docs/configuration.md.in (the prose around the key tables):
# `make config-doc` rewrites it; the test config_doc_is_current fails when the checked-in file is stale.
add_executable(bikesim-config-doc tools/config_doc_main.cpp)
target_link_libraries(bikesim-config-doc PRIVATE bikesim_config)
bikesim_target_defaults(bikesim-config-doc)
add_custom_target(config-doc
  COMMAND bikesim-config-doc ${PROJECT_SOURCE_DIR}/docs/configuration.md.in ${PROJECT_SOURCE_DIR}/docs/configuration.md
  COMMENT "Generating docs/configuration.md from the config schema")
