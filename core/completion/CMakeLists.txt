nbv_add_library(nbv_completion SOURCES superellipsoid_fit.cc PUBLIC_DEPS nbv_common nbv_geometry
                    PRIVATE_DEPS Ceres::ceres)
