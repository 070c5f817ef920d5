nbv_add_library(nbv_metrics SOURCES matching.cc chamfer.cc statistics.cc
  PUBLIC_DEPS nbv_common nbv_geometry)
