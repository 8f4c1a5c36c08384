# libFuzzer targets (clang only): configured by tools/fuzz.sh with
# -DLEVELICE_FUZZ=ON, the whole project then built with coverage
# instrumentation and AddressSanitizer + UBSan (top-level CMakeLists.txt).
foreach(target fuzz_scene fuzz_hull)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scene PRIVATE levelice_scenes)
target_link_libraries(fuzz_hull PRIVATE levelice_ice levelice_bullet)
