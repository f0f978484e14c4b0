# Generates C++ headers (and Python modules, for the scripts) from lcmtypes/*.lcm at build time with
# Debian's lcm-gen. Nothing generated is committed. C++: #include <lcmtypes/lidar_t.hpp>.
find_program(LCM_GEN lcm-gen PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LCM_GEN)
  find_program(LCM_GEN lcm-gen REQUIRED)
endif()
file(GLOB BOTLAB_LCM_FILES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/lcmtypes/*.lcm")
set(LCMTYPES_GEN_DIR "${CMAKE_BINARY_DIR}/gen")
set(LCMTYPES_PY_DIR "${CMAKE_BINARY_DIR}/gen/python")
set(_lcm_headers "")
foreach(_f ${BOTLAB_LCM_FILES})
  get_filename_component(_n ${_f} NAME_WE)
  list(APPEND _lcm_headers "${LCMTYPES_GEN_DIR}/lcmtypes/${_n}.hpp")
endforeach()
add_custom_command(
  OUTPUT ${_lcm_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${LCMTYPES_GEN_DIR}/lcmtypes" "${LCMTYPES_PY_DIR}"
  COMMAND ${LCM_GEN} -x --cpp-hpath "${LCMTYPES_GEN_DIR}/lcmtypes" ${BOTLAB_LCM_FILES}
  COMMAND ${LCM_GEN} -p --ppath "${LCMTYPES_PY_DIR}" ${BOTLAB_LCM_FILES}
  DEPENDS ${BOTLAB_LCM_FILES}
  COMMENT "lcm-gen: C++ and Python message types"
  VERBATIM)
add_custom_target(lcmtypes_gen DEPENDS ${_lcm_headers})
add_library(lcmtypes INTERFACE)
add_dependencies(lcmtypes lcmtypes_gen)
target_include_directories(lcmtypes INTERFACE "${LCMTYPES_GEN_DIR}")
# The generated message structs are header-only (lcm_coretypes.h): they need LCM's headers, not its library.
# Only the adapters that talk to a bus or a log link PkgConfig::LCM (botlab_lcm in src/common).
target_include_directories(lcmtypes INTERFACE ${LCM_INCLUDE_DIRS})
