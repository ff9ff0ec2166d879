target_link_libraries(${target} PRIVATE fednav_io)
