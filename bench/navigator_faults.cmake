target_link_libraries(bench_${name} PRIVATE CLI11::CLI11)
