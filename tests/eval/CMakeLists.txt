# The eval suite reads trajectory files through io. Its CLI test runs ${CMAKE_BINARY_DIR}/fednav when
# it has been built (`make build` builds everything) and skips with a message otherwise; it does not
# depend on the fednav target so that this suite builds while other modules are mid-change.
target_link_libraries(${target} PRIVATE fednav_io nlohmann_json::nlohmann_json)
