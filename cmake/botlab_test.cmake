# botlab_add_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS l] [TIMEOUT s])
include(GoogleTest)
# A GoogleTest executable registered with CTest. Tests find data through BOTLAB_DATA_DIR and the
# optional real data through BOTLAB_SHARED_DIR (skip with GTEST_SKIP when it is missing).
function(botlab_add_test NAME)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${NAME} ${T_SOURCES})
  target_link_libraries(${NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${NAME} PRIVATE
    BOTLAB_DATA_DIR="${BOTLAB_DATA_DIR}"
    BOTLAB_SHARED_DIR="${BOTLAB_SHARED_DIR}"
    BOTLAB_BINARY_DIR="${CMAKE_BINARY_DIR}"
    BOTLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # One ctest entry per test case, so a case that skips (GTEST_SKIP, e.g. without ../shared) is reported
  # as skipped (gtest_discover_tests matches GoogleTest's SKIPPED line) instead of hiding inside a passing
  # binary. The cases of one binary run one at a time (they may share a temporary directory or an LCM port);
  # different binaries run in parallel.
  set(props TIMEOUT ${T_TIMEOUT} RESOURCE_LOCK ${NAME})
  if(T_LABELS)
    list(APPEND props LABELS "${T_LABELS}")
  endif()
  gtest_discover_tests(${NAME}
    TEST_PREFIX "${NAME}."
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES ${props})
endfunction()

# botlab_add_benchmark(NAME SOURCES ... LIBS ...): a Google Benchmark executable (not a test).
function(botlab_add_benchmark NAME)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT benchmark_FOUND OR BOTLAB_SANITIZE)  # benchmarks measure speed: not in the sanitizer build
    return()
  endif()
  add_executable(${NAME} ${B_SOURCES})
  target_link_libraries(${NAME} PRIVATE ${B_LIBS} benchmark::benchmark Threads::Threads)
  target_compile_definitions(${NAME} PRIVATE
    BOTLAB_DATA_DIR="${BOTLAB_DATA_DIR}" BOTLAB_SHARED_DIR="${BOTLAB_SHARED_DIR}")
endfunction()
