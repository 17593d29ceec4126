# Included into msgs/ (CMAKE_PROJECT_ornithopter_msgs_INCLUDE) when the interfaces are
# generated against the ROS 2 Jazzy wheels from PyPI instead of a ROS install.
#
# The wheels' exported `*__rosidl_generator_py` targets carry the include directories of the
# machine that built them (/opt/python/cp311-cp311/include/python3.11 and its numpy), which do
# not exist here, so CMake refuses to generate. At the end of the directory (after every
# find_package) this replaces them with this interpreter's (Python3_INCLUDE_DIRS,
# Python3_NumPy_INCLUDE_DIRS, found by rosidl_generator_py).
set(_ORNITHOPTER_WHEEL_PYTHON_PREFIX "/opt/python/cp311-cp311")

function(_ornithopter_fix_wheel_python_includes)
  get_property(_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs OR NOT _dirs MATCHES "${_ORNITHOPTER_WHEEL_PYTHON_PREFIX}")
      continue()
    endif()
    set(_fixed "")
    foreach(_dir IN LISTS _dirs)
      if(_dir MATCHES "numpy")
        list(APPEND _fixed ${Python3_NumPy_INCLUDE_DIRS})
      elseif(_dir MATCHES "^${_ORNITHOPTER_WHEEL_PYTHON_PREFIX}")
        list(APPEND _fixed ${Python3_INCLUDE_DIRS})
      else()
        list(APPEND _fixed "${_dir}")
      endif()
    endforeach()
    list(REMOVE_DUPLICATES _fixed)
    set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fixed}")
  endforeach()
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL _ornithopter_fix_wheel_python_includes)
