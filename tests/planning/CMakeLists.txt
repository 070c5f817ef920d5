nbv_add_test(planning_test
  SOURCES
    viewpoint_test.cc
    dissimilarity_test.cc
    gains_test.cc
    samplers_test.cc
    planner_conformance_test.cc
  DEPS nbv_planning)
