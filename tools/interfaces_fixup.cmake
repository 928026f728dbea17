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

# Only the generators that Python needs (tools/build_interfaces.py --typesupports python passes
# the C++ ones in VENDORED_INTERFACES_SKIP_GENERATORS).  Each rosidl generator registers itself
# on the extension point rosidl_generate_idl_interfaces when its package is found, and
# rosidl_generate_interfaces() runs every one registered; rosidl has no switch to leave one out
# (STATIC_ROSIDL_TYPESUPPORT_C only narrows the C dispatch), so each find_package() is followed
# by dropping the skipped ones from that list.  CMake keeps the original command as
# _find_package for such an override (vcpkg's toolchain overrides find_package the same way).
if(VENDORED_INTERFACES_SKIP_GENERATORS)
  macro(find_package)
    _find_package(${ARGV})
    foreach(_vendored_skip IN LISTS VENDORED_INTERFACES_SKIP_GENERATORS)
      list(FILTER AMENT_EXTENSIONS_rosidl_generate_idl_interfaces
        EXCLUDE REGEX "^${_vendored_skip}:")
    endforeach()
  endmacro()
endif()

# Unity builds of the type support and Python extension libraries (their generated sources, one
# per interface, compiled as one translation unit each: the Fast DDS headers are parsed once,
# not once per interface; a third of the build).  tools/build_interfaces.py --typesupports
# python sets VENDORED_INTERFACES_UNITY_BUILD.  The C structs' library is left as it is: its
# *__description.c files define the same static names.
function(_vendored_interfaces_unity_build)
  foreach(_suffix rosidl_typesupport_c rosidl_typesupport_fastrtps_c
      rosidl_typesupport_introspection_c rosidl_generator_py)
    if(TARGET ${PROJECT_NAME}__${_suffix})
      set_target_properties(${PROJECT_NAME}__${_suffix} PROPERTIES
        UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
    endif()
  endforeach()
endfunction()

if(VENDORED_INTERFACES_UNITY_BUILD)
  cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}"
    CALL _vendored_interfaces_unity_build)
endif()
