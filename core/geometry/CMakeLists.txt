nbv_add_library(nbv_geometry SOURCES intrinsics.cc kd_tree.cc radius_grid.cc triangle_mesh.cc superellipsoid.cc voxel_set.cc
  PUBLIC_DEPS nbv_common Eigen3::Eigen PRIVATE_DEPS nanoflann::nanoflann)
