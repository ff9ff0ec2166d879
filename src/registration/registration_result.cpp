#include <fednav/registration/registration_result.hpp>

namespace fednav::registration {

const char* to_string(Failure failure) {
  switch (failure) {
    case Failure::none:
      return "none";
    case Failure::too_few_points:
      return "too_few_points";
    case Failure::too_few_keypoints:
      return "too_few_keypoints";
    case Failure::too_few_matches:
      return "too_few_matches";
    case Failure::no_consensus:
      return "no_consensus";
    case Failure::no_overlap:
      return "no_overlap";
    case Failure::degenerate:
      return "degenerate";
    case Failure::not_converged:
      return "not_converged";
  }
  return "unknown";
}

}  // namespace fednav::registration
