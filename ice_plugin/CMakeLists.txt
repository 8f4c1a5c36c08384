# The ice: hull waterline geometry, ice edge and its broadphase index, contact
# zones, crushing/bending forces (pure), edge update after bending, Lindqvist.
# Depends on Eigen; on Bullet only for the btDbvt index of the ice edge.
file(GLOB LEVELICE_ICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(levelice_ice STATIC ${LEVELICE_ICE_SOURCES})
add_library(levelice::ice ALIAS levelice_ice)
target_include_directories(levelice_ice PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(levelice_ice PUBLIC Eigen3::Eigen PRIVATE levelice_bullet levelice_warnings)
