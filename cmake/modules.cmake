# The modules of selfassess and the order in which they may use one another
# (DESIGN.md section 1). This table is the one place that order is written:
#  - selfassess_module() links each module to the modules it uses and gives it an
#    include root holding only their folders, so a forbidden #include does not build;
#  - the layering test (tests/layering/, cmake/check_layering.cmake) reads it and names
#    every forbidden #include in every file of a module, headers included;
#  - README.md shows it, and the test checks that README.md's table says the same.
#
# One entry per module: "name|folder|modules it uses directly". A module may include
# the headers of the modules it uses and of everything those use in turn.
set(SELFASSESS_MODULE_TABLE
  "model|model|"
  "estimators|estimators|model"
  "plans|plans|estimators"
  "goalmgr|goalmgr|plans"
  "data|data|model"
  "nao|nao|goalmgr"
  "dialogue|dialogue|goalmgr"
  "reports|notebooks-free-reports|data,plans"
  "cli|cli|data,dialogue,nao,reports"
)

# selfassess_module_entry(NAME FOLDER_VAR USES_VAR): the folder of module NAME and the
# modules it uses directly, from the table; a fatal error for a name not in it.
function(selfassess_module_entry name folder_var uses_var)
  foreach(entry ${SELFASSESS_MODULE_TABLE})
    string(REPLACE "|" ";" fields "${entry}")
    list(LENGTH fields count)
    list(GET fields 0 module)
    if(module STREQUAL name)
      list(GET fields 1 folder)
      set(uses "")
      if(count GREATER 2)
        list(GET fields 2 uses_text)
        string(REPLACE "," ";" uses "${uses_text}")
      endif()
      set(${folder_var} "${folder}" PARENT_SCOPE)
      set(${uses_var} "${uses}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "cmake/modules.cmake: no module '${name}' in SELFASSESS_MODULE_TABLE")
endfunction()

# selfassess_module_closure(NAME RESULT_VAR): every module NAME may use, directly or
# through the modules it uses (NAME itself not included), in table order.
function(selfassess_module_closure name result_var)
  set(closure "")
  set(frontier "${name}")
  while(frontier)
    list(POP_FRONT frontier current)
    selfassess_module_entry(${current} folder uses)
    foreach(used ${uses})
      if(NOT used IN_LIST closure)
        list(APPEND closure ${used})
        list(APPEND frontier ${used})
      endif()
    endforeach()
  endwhile()
  set(ordered "")
  foreach(entry ${SELFASSESS_MODULE_TABLE})
    string(REPLACE "|" ";" fields "${entry}")
    list(GET fields 0 module)
    if(module IN_LIST closure)
      list(APPEND ordered ${module})
    endif()
  endforeach()
  set(${result_var} "${ordered}" PARENT_SCOPE)
endfunction()
