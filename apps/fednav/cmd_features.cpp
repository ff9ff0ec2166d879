// fednav features: keypoints of one cloud by Voxel-SIFT (the paper's detector and descriptor) or ISS
// (docs/design.md).
#include "command.hpp"

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/core/error.hpp>
#include <fednav/features/iss.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/io/cloud_io.hpp>

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <string>

namespace fednav::cli {
namespace {

struct FeaturesOptions {
  std::string input;
  std::string method = "voxel-sift";
  std::string out;
  double voxel = 0.0;
  double salient_radius = 0.0;
  double non_max_radius = 0.0;
  bool json = false;
};

int run_features(const FeaturesOptions& o) {
  if (o.method != "voxel-sift" && o.method != "iss") {
    throw Error("--method: expected voxel-sift or iss, got '" + o.method + "'");
  }
  const io::CloudReadResult in = io::read_cloud_file(o.input);
  features::VoxelSiftConfig vs;
  if (o.voxel > 0.0) vs.voxel_size = o.voxel;
  features::IssConfig iss;
  iss.salient_radius = o.salient_radius;
  iss.non_max_radius = o.non_max_radius;

  const auto start = std::chrono::steady_clock::now();
  const features::Keypoints k = o.method == "iss" ? features::detect_iss(in.cloud, iss) : features::detect_voxel_sift(in.cloud, vs);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!o.out.empty()) io::write_cloud(o.out, cloud::select(in.cloud, k.source_index));
  std::string text = fmt::format("fednav features: {} ({} points{}), method {}: {} keypoints{} in {:.2f} ms\n", o.input,
                                 in.cloud.size(),
                                 in.dropped_non_finite > 0 ? fmt::format(", {} non-finite dropped", in.dropped_non_finite) : "",
                                 o.method, k.size(),
                                 k.descriptors.cols() > 0 ? fmt::format(" with {}-D descriptors", k.descriptors.cols()) : "",
                                 seconds * 1e3);
  if (!o.out.empty()) text += "  keypoints written to " + o.out + "\n";
  if (!o.json) {
    std::cout << text;
    return 0;
  }
  std::cerr << text;
  print_json({{"points", in.cloud.size()},
              {"keypoints", k.size()},
              {"seconds", seconds},
              {"method", o.method},
              {"dropped_non_finite", in.dropped_non_finite},
              {"descriptor_size", k.descriptors.cols()}});
  return 0;
}

}  // namespace

void add_features_command(CLI::App& app) {
  auto options = std::make_shared<FeaturesOptions>();
  add_command(
      app, "features",
      "Keypoints of one cloud (PCD, PLY, KITTI .bin or fednav .bin): voxel-sift is the paper's detector with\n"
      "its descriptor; iss is Intrinsic Shape Signatures (Zhong 2009). --out writes the keypoints as a cloud\n"
      "(PCD as DATA binary, or PLY, by extension). The time excludes file I/O.",
      [options](CLI::App& sub) {
        sub.add_option("--input", options->input, "input cloud")->required();
        sub.add_option("--method", options->method, "voxel-sift | iss")->capture_default_str();
        sub.add_option("--out", options->out, "write the keypoints to this cloud file (.pcd, .ply or .bin)");
        sub.add_option("--voxel", options->voxel, "voxel-sift: voxel edge in m (default 0.25, for 16-line scans)");
        sub.add_option("--salient-radius", options->salient_radius, "iss: salient radius in m (default 6x resolution)");
        sub.add_option("--non-max-radius", options->non_max_radius, "iss: non-maximum radius in m (default 4x resolution)");
        sub.add_flag("--json", options->json, "print one JSON object on stdout");
      },
      [options]() { return run_features(*options); });
}

}  // namespace fednav::cli
