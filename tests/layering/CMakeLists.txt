# The module order (cmake/modules.cmake) checked file by file by scripts/check-layering:
# the tree has no forbidden #include and README.md shows the table; and the check fails,
# naming file, line and header, on a fixture with one.
find_program(SELFASSESS_PYTHON python3 REQUIRED)
set(check ${SELFASSESS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check-layering)

add_test(NAME Layering.NoModuleIncludesAHeaderItMayNotUse
         COMMAND ${check} --root ${PROJECT_SOURCE_DIR} --readme ${PROJECT_SOURCE_DIR}/README.md)

# The fixture: model/forbidden_include.h includes goalmgr/goal.h on its line 4.
set(fixture --root ${CMAKE_CURRENT_SOURCE_DIR}/forbidden
            --table ${PROJECT_SOURCE_DIR}/cmake/modules.cmake --partial)
add_test(NAME Layering.AForbiddenIncludeFailsTheCheck COMMAND ${check} ${fixture})
set_tests_properties(Layering.AForbiddenIncludeFailsTheCheck PROPERTIES WILL_FAIL TRUE)
add_test(NAME Layering.AForbiddenIncludeIsNamedWithFileAndLine COMMAND ${check} ${fixture})
set_tests_properties(Layering.AForbiddenIncludeIsNamedWithFileAndLine PROPERTIES
  PASS_REGULAR_EXPRESSION
  "model/forbidden_include.h:4: model may not include goalmgr/goal.h \\(model uses: nothing\\)")
