# Bullet for the build: one precision, chosen by LEVELICE_BULLET_DOUBLE
# (Debian's default, single precision, unless ON), found with CMake's own
# FindBullet module (Debian's BulletConfig.cmake has broken relative paths,
# PLATFORM.md).  Makes the INTERFACE target levelice_bullet (exported as
# levelice::bullet; the installed package fills in the Bullet paths it finds
# on the user's machine) and the header levelice/config.hpp, which records
# the precision for the compile-time check in attached_ship.hpp.
option(LEVELICE_BULLET_DOUBLE "build against double-precision Bullet (Debian's -float64 libraries)" OFF)
include(${CMAKE_CURRENT_LIST_DIR}/LeveliceFindBullet.cmake)
levelice_find_bullet("${LEVELICE_BULLET_DOUBLE}" LEVELICE_BULLET_ERROR)
if(LEVELICE_BULLET_ERROR OR NOT BULLET_FOUND)
  message(FATAL_ERROR "Bullet not found, or of the wrong precision. ${LEVELICE_BULLET_ERROR}")
endif()
add_library(levelice_bullet INTERFACE)
set_target_properties(levelice_bullet PROPERTIES EXPORT_NAME bullet)
target_include_directories(levelice_bullet SYSTEM INTERFACE $<BUILD_INTERFACE:${BULLET_INCLUDE_DIRS}>)
target_include_directories(levelice_bullet INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
target_link_libraries(levelice_bullet INTERFACE $<BUILD_INTERFACE:${BULLET_LIBRARIES}>)
if(LEVELICE_BULLET_DOUBLE)
  target_compile_definitions(levelice_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
  set(LEVELICE_BULLET_DOUBLE_01 1)
  set(LEVELICE_BULLET_PRECISION_NAME "double-precision Bullet (btScalar = double)")
else()
  set(LEVELICE_BULLET_DOUBLE_01 0)
  set(LEVELICE_BULLET_PRECISION_NAME "single-precision Bullet (btScalar = float)")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/config.hpp.in ${PROJECT_BINARY_DIR}/include/levelice/config.hpp @ONLY)
