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
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d)  # vision: ORB baseline (inside vision/orb_odometry.cpp)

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
  include(GoogleTest)
endif()
