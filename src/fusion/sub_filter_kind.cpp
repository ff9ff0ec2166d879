#include <fednav/fusion/sub_filter_kind.hpp>

namespace fednav::fusion {

const char* to_string(SubFilterKind kind) {
  switch (kind) {
    case SubFilterKind::kLidar:
      return "lidar";
    case SubFilterKind::kVisual:
      return "visual";
    case SubFilterKind::kOdometry:
      return "odometry";
    case SubFilterKind::kGnss:
      return "gnss";
  }
  return "?";
}

}  // namespace fednav::fusion
