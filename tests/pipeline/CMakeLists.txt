# The pipeline suite simulates small datasets with the sim module and reads them through io.
target_link_libraries(${target} PRIVATE fednav_sim nlohmann_json::nlohmann_json)
