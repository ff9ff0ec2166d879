# Benchmark programs: bench/<name>.cpp -> bench/bench_<name>. Each prints its figures and the ratio
# against the reference implementation it is compared with, run in the same process.
get_property(modules GLOBAL PROPERTY FEDNAV_MODULES)
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS sources)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE ${modules})
  target_compile_definitions(bench_${name} PRIVATE FEDNAV_SHARED_DATA_DIR="${FEDNAV_SHARED_DATA_DIR}")
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake")  # extra peers for this benchmark (PCL, Open3D)
  endif()
endforeach()
