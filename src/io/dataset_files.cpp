// Helpers shared by the layout readers: listing numbered files, pairing them with a times file,
// PNG sizes, ground truth from poses, rates.
#include <fednav/core/error.hpp>
#include <fednav/core/order_statistics.hpp>

#include "io/dataset_readers.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace fednav::io::detail {

std::vector<FileEntry> index_listed_files(const std::string& folder, std::vector<std::string>& notes) {
  const fs::path list = fs::path(folder) / "data.csv";
  std::vector<FileEntry> out;
  std::size_t missing = 0;
  std::string first_missing;
  for (FileEntry& e : read_file_list_csv(list.string())) {
    const fs::path file = fs::path(folder) / "data" / e.filename;
    if (!fs::exists(file)) {
      if (missing++ == 0) first_missing = file.string();
      continue;
    }
    out.push_back({e.time, file.string()});
  }
  if (missing > 0) {
    notes.push_back(list.string() + ": " + std::to_string(missing) +
                    " listed files are missing (first: " + first_missing + "); they are skipped");
  }
  return out;
}

std::vector<NumberedFile> list_numbered_files(const std::string& folder, const std::string& extension,
                                              std::size_t& ignored) {
  std::vector<NumberedFile> files;
  ignored = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string stem = entry.path().stem().string();
    const bool numbered = entry.path().extension() == extension && !stem.empty() && stem.size() < 19 &&
                          std::all_of(stem.begin(), stem.end(), [](unsigned char ch) { return std::isdigit(ch); });
    if (!numbered || !entry.is_regular_file()) {
      ++ignored;
      continue;
    }
    files.push_back({static_cast<std::size_t>(std::stoull(stem)), fs::absolute(entry.path()).string()});
  }
  if (ec) throw FileError(folder, "cannot list folder: " + ec.message());
  std::sort(files.begin(), files.end(), [](const NumberedFile& a, const NumberedFile& b) { return a.index < b.index; });
  for (std::size_t k = 1; k < files.size(); ++k) {
    if (files[k].index == files[k - 1].index) {
      throw FileError(files[k].path, "has the same frame number as " + files[k - 1].path);
    }
  }
  return files;
}

std::vector<FileEntry> pair_files_with_times(const std::vector<NumberedFile>& files, const std::vector<Time>& times,
                                             const std::string& times_source, const std::string& folder, bool strict,
                                             std::vector<std::string>& notes) {
  if (strict && files.size() != times.size()) {
    throw FileError(times_source, "has " + std::to_string(times.size()) + " times but " + folder + " has " +
                                      std::to_string(files.size()) + " files: the counts must match");
  }
  std::vector<FileEntry> entries;
  entries.reserve(files.size());
  for (const NumberedFile& f : files) {
    if (f.index >= times.size()) {
      throw FileError(times_source, "has " + std::to_string(times.size()) + " times, too few for frame " +
                                        std::to_string(f.index) + " (" + f.path + ")");
    }
    entries.push_back({times[f.index], f.path});
  }
  if (strict) {
    for (std::size_t k = 0; k < files.size(); ++k) {
      if (files[k].index != k) {
        throw FileError(files[k].path, "frame number " + std::to_string(files[k].index) + " where " +
                                           std::to_string(k) + " was expected (frames must be numbered from 0)");
      }
    }
  } else if (files.size() < times.size()) {
    notes.push_back(folder + ": " + std::to_string(times.size() - files.size()) + " of the " +
                    std::to_string(times.size()) + " frames in " + times_source + " have no file; they are skipped");
  }
  return entries;
}

void png_size(const std::string& path, int& width, int& height) {
  std::ifstream in(path, std::ios::binary);
  unsigned char header[24] = {};
  if (!in || !in.read(reinterpret_cast<char*>(header), sizeof(header))) {
    throw FileError(path, "cannot read PNG header");
  }
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (!std::equal(kSignature, kSignature + 8, header) || !std::equal(header + 12, header + 16, "IHDR")) {
    throw FileError(path, "not a PNG file");
  }
  auto be32 = [&](int at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  const std::uint32_t w = be32(16), h = be32(20);
  if (w == 0 || h == 0 || w > 1u << 16 || h > 1u << 16) throw FileError(path, "implausible PNG size");
  width = static_cast<int>(w);
  height = static_cast<int>(h);
}

std::vector<NavState> states_from_poses(const std::vector<StampedPose>& poses) {
  std::vector<NavState> states(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    states[k].time = poses[k].time;
    states[k].T_world_body = poses[k].T_world_body;
  }
  return states;
}

std::vector<NavState> states_from_pose_rows(const std::vector<Time>& times,
                                            const std::vector<Eigen::Matrix<double, 3, 4>>& rows) {
  std::vector<StampedPose> poses(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topRows<3>() = rows[k];
    poses[k] = {times[k], SE3(T)};
  }
  return states_from_poses(poses);
}

double median_rate_hz(const std::vector<Time>& times, double fallback) {
  if (times.size() < 2) return fallback;
  std::vector<double> dt(times.size() - 1);
  for (std::size_t k = 1; k < times.size(); ++k) dt[k - 1] = times[k] - times[k - 1];
  const double median = upper_median(std::move(dt), 0.0);
  return median > 0.0 ? 1.0 / median : fallback;
}

double median_rate_hz(const std::vector<FileEntry>& entries, double fallback) {
  std::vector<Time> times(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) times[k] = entries[k].time;
  return median_rate_hz(times, fallback);
}

}  // namespace fednav::io::detail
