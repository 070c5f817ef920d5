nbv_add_library(nbv_config SOURCES archive.cc config_check.cc yaml_archive.cc json_archive.cc csv_archive.cc PUBLIC_DEPS nbv_common PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)
