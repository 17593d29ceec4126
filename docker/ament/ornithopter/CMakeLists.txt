# Ament package `ornithopter`: installs prebuilt Rust binaries and the repository's config/.
# Nothing is compiled here (LANGUAGES NONE); cargo builds the binaries beforehand:
#   cargo build --release --locked -p ornithopter_ros --bins -p ornithopter
# Inside the repository the defaults below find everything; the Dockerfile passes both paths.
cmake_minimum_required(VERSION 3.8)
project(ornithopter NONE)

find_package(ament_cmake REQUIRED)

get_filename_component(_repo "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
set(ORNITHOPTER_BIN_DIR "${_repo}/target/release" CACHE PATH
  "Directory holding the release binaries built by cargo")
set(ORNITHOPTER_CONFIG_DIR "${_repo}/config" CACHE PATH
  "The repository's config/ directory (parameters, launch file, URDF, RViz view)")

# One binary per node (docs/architecture.md), the one-command suite runner, and the `ornithopter` CLI.
set(_binaries motor_node wing_node body_node aggregator_node sim_clock_node suite_launcher
  ornithopter)
set(_config_files ornithopter.yaml ornithopter.urdf ornithopter.rviz)

foreach(_bin IN LISTS _binaries)
  if(NOT EXISTS "${ORNITHOPTER_BIN_DIR}/${_bin}")
    message(FATAL_ERROR "missing ${ORNITHOPTER_BIN_DIR}/${_bin}: run cargo build --release "
      "--locked -p ornithopter_ros --bins -p ornithopter first, or set ORNITHOPTER_BIN_DIR")
  endif()
  install(PROGRAMS "${ORNITHOPTER_BIN_DIR}/${_bin}" DESTINATION lib/${PROJECT_NAME})
endforeach()

foreach(_file IN LISTS _config_files)
  if(NOT EXISTS "${ORNITHOPTER_CONFIG_DIR}/${_file}")
    message(FATAL_ERROR "missing ${ORNITHOPTER_CONFIG_DIR}/${_file} (set ORNITHOPTER_CONFIG_DIR)")
  endif()
  install(FILES "${ORNITHOPTER_CONFIG_DIR}/${_file}" DESTINATION share/${PROJECT_NAME}/config)
endforeach()

install(FILES "${ORNITHOPTER_CONFIG_DIR}/launch/ornithopter.launch.py"
  DESTINATION share/${PROJECT_NAME}/launch)

ament_package()
