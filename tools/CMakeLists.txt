# The `levelice` command and the benchmark programs: thin, they parse
# arguments and call the layers.  tools/cli/ holds the subcommands as a
# library, so the tests (and later tools) can call them in-process.
file(GLOB LEVELICE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# FFTW for the spectra: Debian ships pkg-config files, no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_library(levelice_cli STATIC ${LEVELICE_CLI_SOURCES})
target_include_directories(levelice_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(levelice_cli PUBLIC levelice_scenes levelice_engine nlohmann_json::nlohmann_json
  CLI11::CLI11 PRIVATE PkgConfig::FFTW3 levelice_warnings)
target_link_libraries(levelice_cli PUBLIC levelice_render)
if(LEVELICE_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(levelice_cli PRIVATE MPI::MPI_CXX)
    target_compile_definitions(levelice_cli PRIVATE LEVELICE_HAVE_MPI)
    set(LEVELICE_MPIEXEC ${MPIEXEC_EXECUTABLE} PARENT_SCOPE)
  else()
    message(WARNING "levelice: MPI not found: the sweeps run on one machine only "
      "(libopenmpi-dev and openmpi-bin: bash tools/setup-debian.sh), or configure with -DLEVELICE_MPI=OFF")
  endif()
endif()

add_executable(levelice levelice.cpp)
target_link_libraries(levelice PRIVATE levelice_cli levelice_warnings)

# The benchmark (issue 8): build/bin/levelice-bench; never part of ctest.
add_executable(levelice-bench bench/levelice_bench.cpp)
target_link_libraries(levelice-bench PRIVATE levelice_scenes levelice_engine CLI11::CLI11 levelice_warnings)

# The renderer's CPU per frame without simulation or encoder (issue 21):
# build/bin/render-frame-bench SCENE CAMERA [T] [N]; never part of ctest.
add_executable(render-frame-bench bench/render_frame_bench.cpp)
target_link_libraries(render-frame-bench PRIVATE levelice_scenes levelice_engine levelice_render levelice_warnings)
