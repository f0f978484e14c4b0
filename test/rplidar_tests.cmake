# rplidar_driver against the protocol emulator on a pseudo-terminal (ports 7900-7919: the driver tests
# 7900-7909 and 7912-7913, the localization test 7910, the latency benchmark 7911). The emulator is
# written from the protocol description and links nothing of the driver (botlab_lcm only reads logs).
# Real time and several processes: labelled multiprocess.
add_library(rplidar_emulator STATIC rplidar_emulator.cpp)
target_link_libraries(rplidar_emulator PUBLIC Threads::Threads util)

botlab_add_test(rplidar_driver_test SOURCES rplidar_driver_test.cpp LIBS rplidar_emulator botlab_lcm
                LABELS multiprocess TIMEOUT 240)
add_dependencies(rplidar_driver_test rplidar_driver)

# A shipped log's LIDAR through emulator + driver, recorded with lcm-logger, localized with slam_main.
botlab_add_test(rplidar_localization_test SOURCES rplidar_localization_test.cpp LIBS rplidar_emulator botlab_slam
                LABELS multiprocess TIMEOUT 300)
add_dependencies(rplidar_localization_test rplidar_driver slam_main)

# Latency from a revolution's last byte to its lidar_t on LCM (a benchmark, not a test).
if(NOT BOTLAB_SANITIZE)  # benchmarks measure speed: not in the sanitizer build
  add_executable(rplidar_latency_benchmark rplidar_latency_benchmark.cpp)
  target_link_libraries(rplidar_latency_benchmark PRIVATE rplidar_emulator botlab_lcm CLI11::CLI11)
  target_include_directories(rplidar_latency_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(rplidar_latency_benchmark PRIVATE
    BOTLAB_DATA_DIR="${BOTLAB_DATA_DIR}" BOTLAB_SHARED_DIR="${BOTLAB_SHARED_DIR}" BOTLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(rplidar_latency_benchmark rplidar_driver)
endif()
