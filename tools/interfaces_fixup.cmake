# Included right after project() of each vendored interface package (CMAKE_PROJECT_INCLUDE, set
# by tools/build_interfaces.py).  The ROS PyPI wheels' CMake exports name include directories of
# the machine that built them (/opt/python/cp311-cp311/...), which CMake rejects at generate time.
# At the end of the top-level directory, drop the INTERFACE_INCLUDE_DIRECTORIES of imported
# targets that do not exist here (generator expressions are kept).
function(_vendored_interfaces_drop_missing_include_dirs)
  get_directory_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs "${_target}" INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_kept "")
    foreach(_dir IN LISTS _dirs)
      if(_dir MATCHES "^\\$<" OR EXISTS "${_dir}")
        list(APPEND _kept "${_dir}")
      endif()
    endforeach()
    set_target_properties("${_target}" PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
  endforeach()
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}"
  CALL _vendored_interfaces_drop_missing_include_dirs)
