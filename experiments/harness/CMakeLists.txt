# Outputs (PNG, PLY, CSV), the reconstruction pipeline, evaluation and the CLI. The only code that
# sees every module.
nbv_add_library(nbv_harness
  SOURCES atomic_file.cc image_io.cc ply_io.cc views.cc evaluation.cc reconstruction.cc arm_motion.cc
    commands.cc
  PUBLIC_DEPS nbv_common nbv_geometry nbv_config nbv_perception nbv_motion nbv_mapping
              nbv_completion nbv_metrics nbv_sim
  PRIVATE_DEPS PNG::PNG)
add_executable(nbvsc main.cc)
target_link_libraries(nbvsc PRIVATE nbv_harness)
# build/<preset>/nbvsc, the path the README gives.
set_target_properties(nbvsc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
nbv_set_warnings(nbvsc)
