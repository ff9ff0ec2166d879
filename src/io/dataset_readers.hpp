#pragma once
// The layout readers behind Dataset::open (one file each) and the helpers they share
// (dataset_files.cpp). Each reader takes the folder's absolute path and returns what it found;
// every failure is a FileError or ParseError naming the file (and line).

#include <fednav/core/trajectory.hpp>
#include <fednav/io/dataset.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace fednav::io::detail {

DatasetContents read_fednav_folder(const std::string& root);
DatasetContents read_euroc_folder(const std::string& mav0);
DatasetContents read_kitti_odometry(const std::string& root);
DatasetContents read_kitti_raw(const std::string& root);
DatasetContents read_tum_rgbd(const std::string& root);
DatasetContents read_tum_mono(const std::string& root);
DatasetContents read_pcd_folder(const std::string& root);

/// The entries of `folder/data.csv` whose files exist in `folder/data/` (absolute paths); missing
/// ones are skipped and counted in a note.
std::vector<FileEntry> index_listed_files(const std::string& folder, std::vector<std::string>& notes);

/// A file whose name is a frame number (`000042.bin`), as KITTI and PCD folders name them.
struct NumberedFile {
  std::size_t index = 0;
  std::string path;  ///< absolute
};

/// The files `<digits><extension>` in `folder`, by increasing number; other files are counted
/// in `ignored`. Throws FileError when `folder` cannot be listed.
std::vector<NumberedFile> list_numbered_files(const std::string& folder, const std::string& extension,
                                              std::size_t& ignored);

/// Pairs numbered files with `times` (time i for file number i). With `strict`, the counts must be
/// equal (FileError naming `times_source` otherwise); without, a time without a file is skipped and
/// counted in the note added to `notes`. A file numbered past the last time is always an error.
std::vector<FileEntry> pair_files_with_times(const std::vector<NumberedFile>& files, const std::vector<Time>& times,
                                             const std::string& times_source, const std::string& folder, bool strict,
                                             std::vector<std::string>& notes);

/// Width and height of a PNG from its header (the pixels are not decoded). Throws FileError.
void png_size(const std::string& path, int& width, int& height);

/// Ground-truth states from poses (velocities, rates and accelerations left zero).
std::vector<NavState> states_from_poses(const std::vector<StampedPose>& poses);
/// Ground-truth states from KITTI-style 3x4 pose rows [R | t], one per time (same counts).
std::vector<NavState> states_from_pose_rows(const std::vector<Time>& times,
                                            const std::vector<Eigen::Matrix<double, 3, 4>>& rows);

/// The median rate (1 / median spacing) of increasing times; `fallback` with fewer than 2 times.
double median_rate_hz(const std::vector<Time>& times, double fallback);
/// median_rate_hz of the entries' times.
double median_rate_hz(const std::vector<FileEntry>& entries, double fallback);

}  // namespace fednav::io::detail
