# botlab_add_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS l] [TIMEOUT s])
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
  add_test(NAME ${NAME} COMMAND ${NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
  if(T_LABELS)
    set_tests_properties(${NAME} PROPERTIES LABELS "${T_LABELS}")
  endif()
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
