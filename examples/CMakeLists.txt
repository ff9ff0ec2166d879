# Example programs built against the library: each is a complete use of one public API.
add_executable(fednav_navigate navigate.cpp)
target_link_libraries(fednav_navigate PRIVATE fednav_pipeline fednav_options)
