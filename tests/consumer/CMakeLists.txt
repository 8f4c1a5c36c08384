# A project that uses the installed levelice package, as a Bullet user's
# would: not part of the main build.  tools/test-consumer.sh installs
# levelice to a temporary prefix, configures this with
#   cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<prefix>
# builds and runs it.  CONSUMER_FORCE_DOUBLE=ON compiles it with
# BT_USE_DOUBLE_PRECISION against the (float) package: the build must fail
# with levelice's precision message (the script checks that too).
cmake_minimum_required(VERSION 3.25)
project(levelice_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

option(CONSUMER_FORCE_DOUBLE "compile with BT_USE_DOUBLE_PRECISION (must be refused)" OFF)

find_package(levelice 0.1 REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE levelice::levelice)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_compile_definitions(consumer PRIVATE CONSUMER_SCENES_DIR="${levelice_SCENES_DIR}")
if(CONSUMER_FORCE_DOUBLE)
  target_compile_definitions(consumer PRIVATE BT_USE_DOUBLE_PRECISION)
endif()
