# The sim tests compare the built-in worlds and paths with their copies in configs/.
target_compile_definitions(${target} PRIVATE FEDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
