nbv_add_test(mapping_test SOURCES tsdf_map_test.cc occupancy_map_test.cc occupied_voxels_test.cc DEPS nbv_mapping)
