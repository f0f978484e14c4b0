# Fuzz targets. Each target is one source defining LLVMFuzzerTestOneInput.
# botlab_add_fuzz_target(NAME SOURCES ... LIBS ...) gives:
#   - in every build: fuzz_replay_NAME, a CTest that runs each file of corpus/NAME/ and crashes/NAME/
#     through the target (ordinary compiler; under ASan+UBSan in build-sanitize), so found crashes stay
#     fixed;
#   - with -DBOTLAB_FUZZ=ON (clang, see scripts/fuzz.sh): fuzz_NAME, the libFuzzer executable
#     (all built by the target fuzz_all).
# Adding a target is one line here (and seeds in corpus/NAME/).
set(BOTLAB_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
if(BOTLAB_FUZZ)
  add_custom_target(fuzz_all)
endif()

function(botlab_add_fuzz_target NAME)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  if(BOTLAB_FUZZ)
    add_executable(fuzz_${NAME} ${F_SOURCES})
    target_link_libraries(fuzz_${NAME} PRIVATE ${F_LIBS})
    target_include_directories(fuzz_${NAME} PRIVATE ${BOTLAB_FUZZ_DIR})
    target_link_options(fuzz_${NAME} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${NAME})
  else()
    add_executable(fuzz_replay_${NAME} ${F_SOURCES} ${BOTLAB_FUZZ_DIR}/replay_main.cpp)
    target_link_libraries(fuzz_replay_${NAME} PRIVATE ${F_LIBS})
    target_include_directories(fuzz_replay_${NAME} PRIVATE ${BOTLAB_FUZZ_DIR})
    add_test(NAME fuzz_replay_${NAME}
             COMMAND fuzz_replay_${NAME} ${BOTLAB_FUZZ_DIR}/corpus/${NAME} ${BOTLAB_FUZZ_DIR}/crashes/${NAME})
    set_tests_properties(fuzz_replay_${NAME} PROPERTIES TIMEOUT 60 LABELS fuzz)
  endif()
endfunction()

# Readers of files.
botlab_add_fuzz_target(map_file SOURCES fuzz_map_file.cpp LIBS botlab_grid)
botlab_add_fuzz_target(lcm_log SOURCES fuzz_lcm_log.cpp LIBS botlab_lcm)
# Decoding of each incoming message type, then its entry check.
botlab_add_fuzz_target(msg_lidar SOURCES fuzz_msg_lidar.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_occupancy_grid SOURCES fuzz_msg_occupancy_grid.cpp LIBS botlab_grid)
botlab_add_fuzz_target(msg_pose SOURCES fuzz_msg_pose.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_odometry SOURCES fuzz_msg_odometry.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_robot_path SOURCES fuzz_msg_robot_path.cpp LIBS botlab_planning)
botlab_add_fuzz_target(msg_particles SOURCES fuzz_msg_particles.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_motor_command SOURCES fuzz_msg_motor_command.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_exploration_status SOURCES fuzz_msg_exploration_status.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_timestamp SOURCES fuzz_msg_timestamp.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_encoder SOURCES fuzz_msg_encoder.cpp LIBS botlab_lcm)
botlab_add_fuzz_target(msg_imu SOURCES fuzz_msg_imu.cpp LIBS botlab_lcm)
# Readers other issues own: the A* poses file, the CARMEN importer and its gzip line reader.
botlab_add_fuzz_target(poses_file SOURCES fuzz_poses_file.cpp LIBS botlab_planning)
botlab_add_fuzz_target(carmen_import SOURCES fuzz_carmen_import.cpp LIBS botlab_logtools)
botlab_add_fuzz_target(gzip_lines SOURCES fuzz_gzip_lines.cpp LIBS botlab_logtools)
