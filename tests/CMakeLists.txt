nbv_add_test(common_test SOURCES common/eigen_blocking_test.cc common/radix_sort_test.cc common/rng_test.cc
  DEPS nbv_common)
nbv_add_test(geometry_test SOURCES geometry/triangle_mesh_test.cc geometry/intrinsics_test.cc
  geometry/kd_tree_test.cc geometry/radius_grid_test.cc geometry/voxel_set_test.cc
  geometry/box_set_test.cc
  DEPS nbv_geometry)
nbv_add_test(config_test SOURCES config/yaml_archive_test.cc config/json_archive_test.cc config/csv_archive_test.cc DEPS nbv_config)
nbv_add_test(perception_test SOURCES perception/fruit_mask_test.cc perception/depth_to_cloud_test.cc
  perception/outlier_filter_test.cc
  DEPS nbv_perception)
nbv_add_test(motion_test
  SOURCES
    motion/robot_model_test.cc
    motion/ur_ik_test.cc
    motion/reachability_test.cc
    motion/trajectory_test.cc
    motion/path_planner_test.cc
    motion/map_collision_test.cc
    motion/planning_map_test.cc
    motion/self_filter_test.cc
  DEPS nbv_motion nbv_mapping)
nbv_add_test(sim_test
  SOURCES
    sim/plant_test.cc
    sim/sensor_noise_test.cc
    sim/sensor_profile_test.cc
    sim/scenario_test.cc
    sim/render_test.cc
    sim/robot_collision_test.cc
    sim/execution_test.cc
    sim/reachability_scenario_test.cc
  DEPS nbv_sim mujoco::mujoco)
nbv_add_test(harness_test SOURCES harness/cli_test.cc harness/reconstruction_test.cc harness/provenance_test.cc
  harness/trial_test.cc harness/experiment_test.cc harness/records_test.cc harness/runner_test.cc
  harness/arm_motion_test.cc harness/defaults_doc_test.cc harness/determinism_test.cc
  harness/report_test.cc harness/evaluation_test.cc harness/cache_dir_test.cc
  DEPS nbv_harness nlohmann_json::nlohmann_json)
# The runner tests run the nbvsc binary as a user does.
add_dependencies(harness_test nbvsc)
target_compile_definitions(harness_test PRIVATE NBVSC_BINARY="$<TARGET_FILE:nbvsc>")

# The layers' dependency rules (tests/lint_includes.sh), checked on every test run.
add_test(NAME lint.include_rules COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint_includes.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The report's figure script (Debian's python3 with python3-matplotlib), on synthetic CSV files.
add_test(NAME scripts.report_figures
  COMMAND /usr/bin/python3 -m unittest tests/scripts/report_figures_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The side-by-side table of experiments, trial-by-trial differences included (scripts/cell-table.py).
add_test(NAME scripts.cell_table
  COMMAND /usr/bin/python3 -m unittest tests/scripts/cell_table_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The per-cell stage table of an experiment's run (scripts/run-stats.py).
add_test(NAME scripts.run_stats
  COMMAND /usr/bin/python3 -m unittest tests/scripts/run_stats_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The README's results section is what the committed report gives (scripts/update-readme.py).
add_test(NAME readme.results_current
  COMMAND /usr/bin/python3 scripts/update-readme.py --check
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_subdirectory(mapping)
add_subdirectory(completion)
add_subdirectory(metrics)
add_subdirectory(planning)
