# libFuzzer targets: fuzz/<name>_fuzz.cpp -> fuzz/fuzz_<name>, seeds in fuzz/corpus/<name>/.
# Every target fuzzes text parsers of io (and the evaluation in eval); it links those two modules
# only, so that `make fuzz` builds just them with clang (target `fuzzers`).
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp")
add_custom_target(fuzzers)
foreach(src IN LISTS sources)
  get_filename_component(file "${src}" NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name "${file}")
  add_executable(fuzz_${name} ${src})
  target_link_libraries(fuzz_${name} PRIVATE fednav_io fednav_eval)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  add_dependencies(fuzzers fuzz_${name})
endforeach()
