# bikesim_rig_config: the plain structs of the rigs' configuration ([rig.virtual], [rig.can]), the spellings of the
# config's choices, ConfigError, and the checks of several fields of a rig struct. Below both the loader (config/) and
# the backends (hal/sim, hal/can), which take these structs (docs/design.md §2); no TOML, no I/O.
bikesim_add_library(bikesim_rig_config
  SOURCES src/virtual_rig_checks.cpp src/can_rig_checks.cpp
  DEPS bikesim_core)
