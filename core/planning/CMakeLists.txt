# Viewpoint planning: the shared samplers, filters and gains, and the three planners as compositions
# of them.
nbv_add_library(nbv_planning
  SOURCES viewpoint.cc dissimilarity.cc gains.cc samplers.cc planners.cc
  PUBLIC_DEPS nbv_common nbv_geometry nbv_config nbv_mapping nbv_completion)
