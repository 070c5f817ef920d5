nbv_add_library(nbv_motion
  SOURCES
    robot_model.cc
    ur_kinematics.cc
    ur_ik.cc
    reachability.cc
    validity.cc
    map_collision.cc
    path_planner.cc
    link_primitives.cc
    trajectory.cc
    self_filter.cc
  PUBLIC_DEPS nbv_common nbv_geometry nbv_config
  PRIVATE_DEPS urdfdom::urdfdom_model nbv::ompl)
