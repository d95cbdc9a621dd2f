# A project of its own that uses an installed selfassess as any other would: only
# through find_package, with the installed headers and libraries
# (tests/install/consumer_test.cmake configures it with CMAKE_PREFIX_PATH=PREFIX).
cmake_minimum_required(VERSION 3.25)
project(selfassess_consumer LANGUAGES CXX)

find_package(selfassess REQUIRED)
add_executable(app main.cc)
target_link_libraries(app PRIVATE selfassess::plans)
