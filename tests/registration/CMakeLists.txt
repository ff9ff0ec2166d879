# The real-scan tests read PCD files through io/.
target_link_libraries(${target} PRIVATE fednav_io)
