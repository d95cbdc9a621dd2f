# Shared by the install tests (cmake -P scripts): a check of the script's -D
# variables, and a helper that runs a step and stops the test with a message naming
# the step.

# install_test_require(VARIABLE...): a fatal error naming the first -D variable the
# script was not given.
function(install_test_require)
  foreach(variable ${ARGN})
    if(NOT DEFINED ${variable} OR "${${variable}}" STREQUAL "")
      message(FATAL_ERROR "install test: -D${variable}=... not given")
    endif()
  endforeach()
endfunction()

# install_test_run(STEP "what it does" OUTPUT_VARIABLE var COMMAND cmd...
#                  [WORKING_DIRECTORY dir]): runs cmd; when it fails (cannot start,
# a non-zero exit status, a time-out) the test fails with the step, the command and
# everything it printed. Its standard output goes to var.
function(install_test_run)
  cmake_parse_arguments(ARG "" "STEP;OUTPUT_VARIABLE;WORKING_DIRECTORY" "COMMAND" ${ARGN})
  set(directory_option "")
  if(ARG_WORKING_DIRECTORY)
    set(directory_option WORKING_DIRECTORY "${ARG_WORKING_DIRECTORY}")
  endif()
  execute_process(COMMAND ${ARG_COMMAND} ${directory_option}
                  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(NOT status STREQUAL "0")
    string(REPLACE ";" " " command_text "${ARG_COMMAND}")
    message(FATAL_ERROR "install test: ${ARG_STEP} failed (${status})\n"
                        "command: ${command_text}\n"
                        "stdout:\n${output}\nstderr:\n${errors}")
  endif()
  if(ARG_OUTPUT_VARIABLE)
    set(${ARG_OUTPUT_VARIABLE} "${output}" PARENT_SCOPE)
  endif()
endfunction()
