cmake_minimum_required(VERSION 3.25)
project(fednav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FEDNAV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FEDNAV_BUILD_BENCH "Build the benchmark programs in bench/ (make bench)" OFF)
option(FEDNAV_BUILD_APPS "Build the fednav command-line program" ON)
option(FEDNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FEDNAV_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
option(FEDNAV_WERROR "Treat warnings as errors" ON)
# Build speed: a fresh `make test` compiles ~230 files on about one core. Unity builds compile each
# target's sources in batches (shared headers parsed, shared templates instantiated once a batch);
# the precompiled headers hold the standard library, Eigen and GoogleTest.
option(FEDNAV_UNITY_BUILD "Compile each target's sources in unity batches" ON)
option(FEDNAV_PRECOMPILE_HEADERS "Precompile the standard, Eigen and GoogleTest headers" ON)

# Where the shared real recordings live: ../shared/data relative to the project root.
set(FEDNAV_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real recordings")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(FednavDependencies)
include(FednavModule)

# Modules, in dependency order (docs/design.md): each may use only modules listed above it.
fednav_module(core     PUBLIC Eigen3::Eigen)
fednav_module(cloud    PUBLIC fednav_core nanoflann::nanoflann)
fednav_module(io       PUBLIC fednav_core fednav_cloud PRIVATE yaml-cpp fmt::fmt ${PCL_IO_LIBRARIES} PNG::PNG hdf5::hdf5
                fednav_rosbag)
fednav_module(sim      PUBLIC fednav_io PRIVATE embree)
fednav_module(features PUBLIC fednav_cloud)
fednav_module(registration PUBLIC fednav_features fednav_cloud)
fednav_module(lidar    PUBLIC fednav_registration PRIVATE fmt::fmt)
fednav_module(vision   PUBLIC fednav_core PRIVATE ${OpenCV_LIBS})
fednav_module(ins      PUBLIC fednav_core)
fednav_module(fusion   PUBLIC fednav_ins)
fednav_module(eval     PUBLIC fednav_core)
fednav_module(pipeline PUBLIC fednav_io fednav_lidar fednav_vision fednav_fusion fednav_eval
                PRIVATE fmt::fmt nlohmann_json::nlohmann_json yaml-cpp opencv_core opencv_imgproc)

if(FEDNAV_BUILD_APPS)
  add_subdirectory(apps/fednav)
  add_subdirectory(examples)
  if(FEDNAV_HAVE_ROS)
    add_subdirectory(apps/ros)
  endif()
endif()
if(FEDNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FEDNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FEDNAV_FUZZ)
  add_subdirectory(fuzz)
endif()
include(FednavInstall)
