nbv_add_library(nbv_common SOURCES check.cc eigen_blocking.cc error.cc radix_sort.cc rng.cc PUBLIC_DEPS Eigen3::Eigen)
