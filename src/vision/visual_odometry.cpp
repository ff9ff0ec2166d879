#include <fednav/vision/visual_odometry.hpp>

namespace fednav::vision {

const char* to_string(TrackingState state) {
  switch (state) {
    case TrackingState::kInitialising:
      return "initialising";
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kLost:
      return "lost";
  }
  return "unknown";
}

std::string FrameResult::status() const {
  std::string text = to_string(state);
  if (!message.empty()) text += ": " + message;
  return text;
}

}  // namespace fednav::vision
