nbv_add_library(nbv_completion
  SOURCES superellipsoid_fit.cc clustering.cc normals.cc missing_surface.cc shape_tracker.cc
  PUBLIC_DEPS nbv_common nbv_geometry nbv_config PRIVATE_DEPS Ceres::ceres)
