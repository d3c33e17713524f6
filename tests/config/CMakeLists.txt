bikesim_add_test(test_config SOURCES test_config.cpp test_profiles.cpp test_protocol.cpp test_schema.cpp DEPS bikesim_config)
# docs/configuration.md is generated from the schema (bikesim-config-doc); this fails when the checked-in page is stale.
add_test(NAME config_doc_is_current
  COMMAND bikesim-config-doc --check ${PROJECT_SOURCE_DIR}/docs/configuration.md.in
          ${PROJECT_SOURCE_DIR}/docs/configuration.md)
