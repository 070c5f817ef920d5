# Third-party packages, all from Debian 12 (see scripts/install-deps.sh). Each is linked PRIVATE by the
# one module that uses it, so public headers stay std + Eigen.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)  # no version: Debian's config rejects one
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(mujoco 2.2 REQUIRED)
if(NBV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(NBV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(Ceres REQUIRED)      # Ceres::ceres (2.1, static)
find_package(octomap REQUIRED)    # targets octomap, octomath (no namespace), 1.9.7
find_package(nanoflann REQUIRED)  # nanoflann::nanoflann (header-only kd-tree)
find_package(nlohmann_json 3 REQUIRED)  # nlohmann_json::nlohmann_json (header-only JSON, 3.11)
find_package(ompl REQUIRED)       # 1.5.2: no target; wrapped in nbv::ompl below
if(NOT TARGET nbv::ompl)
  add_library(nbv::ompl INTERFACE IMPORTED)
  set_target_properties(nbv::ompl PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
