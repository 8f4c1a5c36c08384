# The `levelice` command and the benchmark programs: thin, they parse
# arguments and call the layers.
add_executable(levelice levelice.cpp)
target_link_libraries(levelice PRIVATE levelice_scenes levelice_engine nlohmann_json::nlohmann_json
  CLI11::CLI11 levelice_warnings)
