# FindLibYAML: libyaml, the C YAML parser (Debian: libyaml-dev), as the imported target
# LibYAML::LibYAML. libyaml ships no CMake package, only pkg-config's yaml-0.1, which
# gives the hints here when pkg-config is there; find_path / find_library do the rest,
# so a consumer of the installed selfassess finds it the same way (the package installs
# this file next to selfassessConfig.cmake).
# Sets LibYAML_FOUND, LibYAML_VERSION (when pkg-config knows it), LibYAML_INCLUDE_DIR,
# LibYAML_LIBRARY.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(PC_LibYAML QUIET yaml-0.1)
endif()

find_path(LibYAML_INCLUDE_DIR NAMES yaml.h HINTS ${PC_LibYAML_INCLUDE_DIRS})
find_library(LibYAML_LIBRARY NAMES yaml HINTS ${PC_LibYAML_LIBRARY_DIRS})
# Known through pkg-config only (yaml.h has no version macro): 0.2.5 on Debian 12.
set(LibYAML_VERSION "${PC_LibYAML_VERSION}")

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LibYAML
  REQUIRED_VARS LibYAML_LIBRARY LibYAML_INCLUDE_DIR
  VERSION_VAR LibYAML_VERSION)

if(LibYAML_FOUND AND NOT TARGET LibYAML::LibYAML)
  add_library(LibYAML::LibYAML UNKNOWN IMPORTED)
  set_target_properties(LibYAML::LibYAML PROPERTIES
    IMPORTED_LOCATION "${LibYAML_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${LibYAML_INCLUDE_DIR}")
endif()
mark_as_advanced(LibYAML_INCLUDE_DIR LibYAML_LIBRARY)
