# robot: the drivers that run on the Mbot. The RPLIDAR protocol is a plain library (bytes in, values out);
# the serial port and LCM are thin adapters around it.
add_library(botlab_rplidar_protocol rplidar_protocol.cpp rplidar_msg.cpp)
target_include_directories(botlab_rplidar_protocol PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(botlab_rplidar_protocol PUBLIC lcmtypes)

add_library(botlab_rplidar_driver rplidar_driver.cpp serial_port.cpp)
target_link_libraries(botlab_rplidar_driver PUBLIC botlab_rplidar_protocol)

add_executable(rplidar_driver rplidar_driver_main.cpp)
target_link_libraries(rplidar_driver PRIVATE botlab_rplidar_driver botlab_lcm PkgConfig::LCM CLI11::CLI11)

botlab_add_test(rplidar_protocol_test SOURCES rplidar_protocol_test.cpp LIBS botlab_rplidar_protocol TIMEOUT 60)
botlab_add_test(rplidar_session_test SOURCES rplidar_driver_test.cpp LIBS botlab_rplidar_driver TIMEOUT 60)
