# selfassess_module(NAME SOURCES file... [PUBLIC_LIBS target...] [PRIVATE_LIBS target...]
#                   [INTERNAL])
#
# The library target of one module of cmake/modules.cmake: selfassess_NAME, alias
# selfassess::NAME (the name a consumer of the installed package uses too).
#  - It links PUBLIC to the modules the table says it uses, and to PUBLIC_LIBS
#    (third-party targets its headers need); PRIVATE_LIBS stay out of its interface.
#  - It compiles against an include root of its own, PROJECT_BINARY_DIR/include-roots/
#    NAME, which holds links to its own folder and to the folders of the modules it may
#    use, and nothing else: `#include "goalmgr/goal.h"` in model/ does not build. No
#    module passes the source tree on to the modules that link it; tests, benchmarks
#    and the program see the whole tree (SELFASSESS_SOURCE_INCLUDE below).
#  - Its headers are installed under include/selfassess/FOLDER, and the installed
#    target finds them there (`#include "plans/plan_assessor.h"`); the library goes to
#    lib and into the export set selfassessTargets (the package of the top-level
#    CMakeLists.txt). Not for an INTERNAL module (the program's own library), which is
#    not installed and which no installed module may use.
include("${CMAKE_CURRENT_LIST_DIR}/modules.cmake")

function(selfassess_module name)
  cmake_parse_arguments(ARG "INTERNAL" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  selfassess_module_entry(${name} folder uses)
  set(target selfassess_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(selfassess::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})

  set(module_links "")
  foreach(used ${uses})
    list(APPEND module_links selfassess::${used})
  endforeach()
  target_link_libraries(${target} PUBLIC ${module_links} ${ARG_PUBLIC_LIBS}
                        PRIVATE ${ARG_PRIVATE_LIBS})
  # The headers use C++23 (std::expected): whoever includes them, a project that
  # imports the installed package too, compiles as C++23.
  target_compile_features(${target} PUBLIC cxx_std_23)

  selfassess_module_closure(${name} closure)
  set(root "${PROJECT_BINARY_DIR}/include-roots/${name}")
  file(REMOVE_RECURSE "${root}")
  file(MAKE_DIRECTORY "${root}")
  foreach(visible ${name} ${closure})
    selfassess_module_entry(${visible} visible_folder visible_uses)
    file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${visible_folder}" "${root}/${visible_folder}"
         SYMBOLIC)
  endforeach()
  target_include_directories(${target}
    PRIVATE "${root}"
    INTERFACE $<INSTALL_INTERFACE:include/selfassess>)

  if(ARG_INTERNAL)
    return()
  endif()
  foreach(source ${ARG_SOURCES})
    if(source MATCHES "\\.h$")
      get_filename_component(subfolder "${source}" DIRECTORY)
      install(FILES ${source} DESTINATION include/selfassess/${folder}/${subfolder})
    endif()
  endforeach()
  install(TARGETS ${target} EXPORT selfassessTargets
          ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
endfunction()

# The whole source tree, for targets that are not modules (tests, benchmarks, the
# program's main): target_include_directories(T PRIVATE ${SELFASSESS_SOURCE_INCLUDE}).
set(SELFASSESS_SOURCE_INCLUDE "${PROJECT_SOURCE_DIR}")
