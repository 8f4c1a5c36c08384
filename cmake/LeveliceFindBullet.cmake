# Finds Bullet of one precision with CMake's own FindBullet module (Debian's
# BulletConfig.cmake has broken relative paths, PLATFORM.md).  Used by the
# build (CMakeLists.txt) and by the installed package (levelice-config.cmake),
# so both find Bullet the same way.
#
#   levelice_find_bullet(<double> <error_var>)
#
# <double>: TRUE for the double-precision build (Debian: the -float64
# libraries, bullet-float64.pc, which needs -DBT_USE_DOUBLE_PRECISION).
# FindBullet only knows the float names, so for double its cache entries are
# pointed at the -float64 libraries first.  Sets BULLET_FOUND,
# BULLET_LIBRARIES and BULLET_INCLUDE_DIRS as FindBullet does.  <error_var>
# receives an empty string, or a one-paragraph message when the project
# already holds Bullet of the other precision: Bullet libraries found earlier
# (BULLET_*_LIBRARY in the cache), or BT_USE_DOUBLE_PRECISION in the
# directory's compile definitions or CMAKE_CXX_FLAGS.  Float and double
# Bullet have the same symbol names, so mixing them links silently and
# breaks at run time; nothing else checks it.
function(levelice_find_bullet double error_var)
  if(double)
    set(suffix "-float64")
    set(want "double-precision")
    set(other "single-precision")
    set(rebuild "OFF")
  else()
    set(suffix "")
    set(want "single-precision")
    set(other "double-precision")
    set(rebuild "ON")
  endif()
  set(problems "")
  foreach(entry DYNAMICS:BulletDynamics COLLISION:BulletCollision MATH:LinearMath SOFTBODY:BulletSoftBody)
    string(REPLACE ":" ";" entry "${entry}")
    list(GET entry 0 var)
    list(GET entry 1 name)
    # does nothing when the entry is already cached (found earlier by the project)
    find_library(BULLET_${var}_LIBRARY NAMES ${name}${suffix} HINTS ${BULLET_ROOT} PATH_SUFFIXES lib)
    set(lib "${BULLET_${var}_LIBRARY}")
    if(lib)
      get_filename_component(lib_name "${lib}" NAME)
      if(double AND NOT lib_name MATCHES "-float64")
        list(APPEND problems "${lib}")
      elseif(NOT double AND lib_name MATCHES "-float64")
        list(APPEND problems "${lib}")
      endif()
    endif()
  endforeach()
  set(msg "")
  if(problems)
    string(REPLACE ";" ", " problems "${problems}")
    set(msg "levelice was built against ${want} Bullet, but this project already uses ${other} Bullet libraries (${problems}). Float and double Bullet must not be mixed: use the ${want} build (Debian: ${want} is bullet${suffix}.pc), or rebuild levelice with -DLEVELICE_BULLET_DOUBLE=${rebuild}.")
  endif()
  get_directory_property(defs COMPILE_DEFINITIONS)
  set(defines_double FALSE)
  if("BT_USE_DOUBLE_PRECISION" IN_LIST defs OR CMAKE_CXX_FLAGS MATCHES "BT_USE_DOUBLE_PRECISION")
    set(defines_double TRUE)
  endif()
  if(NOT msg AND defines_double AND NOT double)
    set(msg "levelice was built against single-precision Bullet (btScalar = float), but this project defines BT_USE_DOUBLE_PRECISION (double-precision Bullet). Float and double Bullet must not be mixed: drop the definition, or rebuild levelice with -DLEVELICE_BULLET_DOUBLE=ON.")
  endif()
  find_package(Bullet MODULE QUIET)
  set(BULLET_FOUND "${BULLET_FOUND}" PARENT_SCOPE)
  set(BULLET_LIBRARIES "${BULLET_LIBRARIES}" PARENT_SCOPE)
  set(BULLET_INCLUDE_DIRS "${BULLET_INCLUDE_DIRS}" PARENT_SCOPE)
  set(${error_var} "${msg}" PARENT_SCOPE)
endfunction()
