# nbv_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#   One static library per module; include paths are rooted at the repository so that headers are
#   included as "core/common/check.h".
function(nbv_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  nbv_set_warnings(${name})
endfunction()

# nbv_add_test(<name> SOURCES ... DEPS ...): one gtest binary per module, tests discovered by CTest.
function(nbv_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  nbv_set_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

# nbv_add_benchmark(<name> SOURCES ... DEPS ...): a Google Benchmark executable in bench/.
function(nbv_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  nbv_set_warnings(${name})
endfunction()

function(nbv_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(NBV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(NBV_SANITIZE)
    # Undefined behaviour aborts (-fno-sanitize-recover): a report that only prints would leave
    # the test passing.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined
                        -fno-sanitize-recover=undefined)
    # Under ASan, Eigen switches to its own offset-pointer aligned allocator. Debian's OMPL (and
    # Ceres) are built without ASan and free Eigen storage with plain free(), so an Eigen
    # template instantiated in our code and freed in theirs is an invalid free. glibc's (and
    # ASan's) malloc is 16-byte aligned on LP64, which is what Eigen assumes without ASan.
    target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endfunction()
