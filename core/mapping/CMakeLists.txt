# nbv_config only for config::Range in TsdfConfig::Serialize (header-only use, no yaml-cpp here).
nbv_add_library(nbv_mapping SOURCES tsdf_map.cc PUBLIC_DEPS nbv_common nbv_geometry nbv_config)
