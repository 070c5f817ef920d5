nbv_add_library(nbv_motion SOURCES robot_model.cc ur_kinematics.cc
  PUBLIC_DEPS nbv_common nbv_geometry PRIVATE_DEPS urdfdom::urdfdom_model)
