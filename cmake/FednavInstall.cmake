# `cmake --install` gives a CMake package: find_package(fednav) defines fednav::core ... fednav::pipeline
# (static libraries, one per module, with their headers) and, when the apps are built, bin/fednav.
include(CMakePackageConfigHelpers)

string(REPLACE ";" " " FEDNAV_OPENCV_COMPONENTS_LIST "${FEDNAV_OPENCV_COMPONENTS}")
get_property(fednav_modules GLOBAL PROPERTY FEDNAV_MODULES)
# fednav_io links the optional ROS 1 bag support privately; a static library's users link it too.
set_target_properties(fednav_rosbag PROPERTIES EXPORT_NAME rosbag_support)
install(TARGETS ${fednav_modules} fednav_rosbag EXPORT fednavTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/fednav" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(FEDNAV_BUILD_APPS)
  install(TARGETS fednav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

set(fednav_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/fednav")
install(EXPORT fednavTargets NAMESPACE fednav:: DESTINATION ${fednav_cmake_dir})
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/fednavConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/fednavConfig.cmake" INSTALL_DESTINATION ${fednav_cmake_dir})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/fednavConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/fednavConfig.cmake" "${PROJECT_BINARY_DIR}/fednavConfigVersion.cmake"
        DESTINATION ${fednav_cmake_dir})
