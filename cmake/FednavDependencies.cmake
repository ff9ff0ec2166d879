# Third-party packages, all from Debian (scripts/install_deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
# HDF5 (serial, Debian's libhdf5-dev) reads the BROAD trials inside src/io/broad_hdf5.cpp only.
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)     # io: PNG images (inside io/image_png.cpp)
find_package(embree 3 REQUIRED) # sim: ray casting (inside sim/embree_ray_caster.cpp)
# vision: ORB baseline (inside vision/orb_odometry.cpp). OpenCV's config defines a target for each of its modules.
set(FEDNAV_OPENCV_COMPONENTS core imgproc features2d calib3d)
find_package(OpenCV REQUIRED COMPONENTS ${FEDNAV_OPENCV_COMPONENTS})

# PCL is used only for PCD I/O (inside one .cpp of io/) and, in tests and benchmarks, as the
# reference implementation we compare against.
# Debian's VTK (pulled in by PCL's config) names MPI::MPI_C without finding it: find it first.
find_package(MPI QUIET COMPONENTS C)
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common io)
set(PCL_IO_LIBRARIES ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

if(FEDNAV_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()
if(FEDNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# ROS 1 bags (optional): Debian's ROS 1 libraries (librosbag-storage-dev with its lz4 and bz2
# decompression, the sensor_msgs / nav_msgs / geometry_msgs / tf2_msgs headers) and OpenCV's
# imgcodecs for CompressedImage. Used inside src/io/rosbag_*.cpp only, through the interface target
# fednav_rosbag, which defines FEDNAV_HAVE_ROSBAG to 1 or 0. Without them the bag reader is not
# built and Dataset::open of a .bag says "fednav was built without ROS 1 bag support".
option(FEDNAV_WITH_ROSBAG "Read ROS 1 bags when Debian's ROS 1 libraries are installed" ON)
add_library(fednav_rosbag INTERFACE)
set(FEDNAV_HAVE_ROSBAG OFF)
if(FEDNAV_WITH_ROSBAG)
  find_path(FEDNAV_ROSBAG_INCLUDE_DIR rosbag/bag.h)
  find_path(FEDNAV_ROS_MSGS_INCLUDE_DIR sensor_msgs/PointCloud2.h)
  find_path(FEDNAV_ROS_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
  find_path(FEDNAV_ROS_GEOMETRY_MSGS_INCLUDE_DIR geometry_msgs/TransformStamped.h)
  find_path(FEDNAV_ROS_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
  find_path(FEDNAV_ROS_SERIALIZATION_INCLUDE_DIR ros/serialization.h)
  # rosbag/bag.h includes pluginlib (for its encryptor plugins), which Debian installs one folder down.
  find_path(FEDNAV_ROS_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
  find_path(FEDNAV_ROS_CLASS_LOADER_INCLUDE_DIR class_loader/multi_library_class_loader.hpp PATH_SUFFIXES class_loader)
  find_path(FEDNAV_ROS_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
  find_path(FEDNAV_ROS_RCUTILS_INCLUDE_DIR rcutils/shared_library.h PATH_SUFFIXES rcutils)
  find_path(FEDNAV_ROS_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
  set(_fednav_ros_libs "")
  set(_fednav_ros_missing "")
  foreach(lib rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge class_loader)
    find_library(FEDNAV_ROS_LIB_${lib} ${lib})
    if(FEDNAV_ROS_LIB_${lib})
      list(APPEND _fednav_ros_libs ${FEDNAV_ROS_LIB_${lib}})
    else()
      list(APPEND _fednav_ros_missing lib${lib})
    endif()
  endforeach()
  set(_fednav_ros_dirs ROSBAG ROS_MSGS ROS_NAV_MSGS ROS_GEOMETRY_MSGS ROS_TF2_MSGS ROS_SERIALIZATION ROS_PLUGINLIB
                       ROS_CLASS_LOADER ROS_RCPPUTILS ROS_RCUTILS ROS_AMENT_INDEX)
  foreach(dir IN LISTS _fednav_ros_dirs)
    if(NOT FEDNAV_${dir}_INCLUDE_DIR)
      list(APPEND _fednav_ros_missing "${dir} headers")
    endif()
  endforeach()
  # OpenCV's config (found above for vision) defines an imported target for every module it has.
  if(NOT TARGET opencv_imgcodecs)
    list(APPEND _fednav_ros_missing "OpenCV imgcodecs")
  endif()
  if(_fednav_ros_missing)
    message(STATUS "fednav: ROS 1 bags not supported (missing: ${_fednav_ros_missing}; scripts/install_deps.sh installs them)")
  else()
    set(FEDNAV_HAVE_ROSBAG ON)
    foreach(dir IN LISTS _fednav_ros_dirs)
      target_include_directories(fednav_rosbag SYSTEM INTERFACE ${FEDNAV_${dir}_INCLUDE_DIR})
    endforeach()
    target_link_libraries(fednav_rosbag INTERFACE ${_fednav_ros_libs} opencv_core opencv_imgcodecs)
    # ROS 1's generated message headers use std::allocator<void>::rebind, which C++20 removed: the
    # files that include them are compiled as C++17 (their code and fednav's headers allow it).
    set(FEDNAV_ROSBAG_CXX_OPTIONS -std=c++17)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/io/rosbag_dataset.cpp ${PROJECT_SOURCE_DIR}/src/io/rosbag_decode.cpp
                                ${PROJECT_SOURCE_DIR}/src/io/rosbag_load.cpp ${PROJECT_SOURCE_DIR}/src/io/rosbag_series.cpp
                                ${PROJECT_SOURCE_DIR}/src/io/rosbag_writer.cpp
                                PROPERTIES COMPILE_OPTIONS "${FEDNAV_ROSBAG_CXX_OPTIONS}" SKIP_PRECOMPILE_HEADERS ON)
    message(STATUS "fednav: ROS 1 bags supported")
  endif()
endif()
if(FEDNAV_HAVE_ROSBAG)
  target_compile_definitions(fednav_rosbag INTERFACE FEDNAV_HAVE_ROSBAG=1)
else()
  target_compile_definitions(fednav_rosbag INTERFACE FEDNAV_HAVE_ROSBAG=0)
endif()

# The ROS 1 node (optional): apps/ros/fednav_node, when the bag support above is on and Debian's
# roscpp, tf2_ros (pkg-config) and diagnostic_msgs are installed (scripts/install_deps.sh). Their
# headers are used inside apps/ros only.
option(FEDNAV_WITH_ROS "Build the ROS 1 node when Debian's roscpp is installed" ON)
set(FEDNAV_HAVE_ROS OFF)
if(FEDNAV_WITH_ROS AND FEDNAV_BUILD_APPS)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(FEDNAV_ROSCPP QUIET IMPORTED_TARGET roscpp tf2_ros)
  endif()
  find_path(FEDNAV_ROS_DIAGNOSTIC_MSGS_INCLUDE_DIR diagnostic_msgs/DiagnosticArray.h)
  set(_fednav_node_missing "")
  if(NOT FEDNAV_HAVE_ROSBAG)
    list(APPEND _fednav_node_missing "ROS 1 bag support")
  endif()
  if(NOT FEDNAV_ROSCPP_FOUND)
    list(APPEND _fednav_node_missing "roscpp/tf2_ros (pkg-config)")
  endif()
  if(NOT FEDNAV_ROS_DIAGNOSTIC_MSGS_INCLUDE_DIR)
    list(APPEND _fednav_node_missing "diagnostic_msgs headers")
  endif()
  # The federation's own messages (apps/ros/msg) are generated by ROS 1's gencpp, a Python 3 module
  # of Debian's system Python (not whichever python3 is first on PATH).
  find_program(FEDNAV_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_file(FEDNAV_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
  find_path(FEDNAV_GENCPP_TEMPLATES msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
  if(NOT FEDNAV_ROS_PYTHON OR NOT FEDNAV_GENCPP OR NOT FEDNAV_GENCPP_TEMPLATES)
    list(APPEND _fednav_node_missing "gencpp (python3-gencpp)")
  endif()
  if(_fednav_node_missing)
    message(STATUS "fednav: ROS 1 node not built (missing: ${_fednav_node_missing}; scripts/install_deps.sh installs them)")
  else()
    set(FEDNAV_HAVE_ROS ON)
    message(STATUS "fednav: ROS 1 node built (fednav_node, its federation messages)")
  endif()
endif()
