# Outputs (PNG, PLY, CSV, JSON records), the view pipeline, evaluation, trials, experiments and the
# runner, and the CLI (commands/, one file per command). The only code that sees every module.
nbv_add_library(nbv_harness
  SOURCES atomic_file.cc cache_dir.cc image_io.cc ply_io.cc views.cc evaluation.cc reconstruction.cc arm_motion.cc
    provenance.cc view_pipeline.cc trial.cc experiment.cc runner.cc report.cc sweep.cc
    commands/cli.cc commands/cli_options.cc commands/render.cc commands/scenario.cc
    commands/reconstruct.cc commands/move.cc commands/trial.cc commands/run.cc
    commands/report.cc
  PUBLIC_DEPS nbv_common nbv_geometry nbv_config nbv_perception nbv_motion nbv_mapping
              nbv_completion nbv_metrics nbv_planning nbv_sim
  PRIVATE_DEPS PNG::PNG)
add_executable(nbvsc main.cc)
target_link_libraries(nbvsc PRIVATE nbv_harness)
# build/<preset>/nbvsc, the path the README gives.
set_target_properties(nbvsc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
nbv_set_warnings(nbvsc)

# Provenance for summary.json (provenance.cc only): the source revision and whether the tree had
# uncommitted changes, taken at configure time; CMake configures again when HEAD moves (a commit,
# checkout or reset rewrites .git/logs/HEAD). Library versions that no header gives come from the
# packages' CMake configs.
set(NBV_GIT_REVISION "unknown")
set(NBV_GIT_DIRTY 0)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE _nbv_rev RESULT_VARIABLE _nbv_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_nbv_rc EQUAL 0 AND _nbv_rev MATCHES "^[0-9a-f]+$")
    set(NBV_GIT_REVISION "${_nbv_rev}")
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      OUTPUT_VARIABLE _nbv_status RESULT_VARIABLE _nbv_rc ERROR_QUIET)
    if(NOT _nbv_rc EQUAL 0 OR NOT _nbv_status STREQUAL "")
      set(NBV_GIT_DIRTY 1)
    endif()
    if(EXISTS "${PROJECT_SOURCE_DIR}/.git/logs/HEAD")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
        "${PROJECT_SOURCE_DIR}/.git/logs/HEAD")
    endif()
  endif()
endif()
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
  "NBV_GIT_REVISION=\"${NBV_GIT_REVISION}\";NBV_GIT_DIRTY=${NBV_GIT_DIRTY};NBV_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";NBV_OCTOMAP_VERSION=\"${octomap_VERSION}\";NBV_YAML_CPP_VERSION=\"${yaml-cpp_VERSION}\"")
target_link_libraries(nbv_harness PRIVATE mujoco::mujoco Ceres::ceres nbv::ompl)
