#include <fednav/core/error.hpp>
#include <fednav/pipeline/methods.hpp>

#include <algorithm>
#include <sstream>

namespace fednav::pipeline {

std::string to_string(Method method) {
  switch (method) {
    case Method::kIns:
      return "ins";
    case Method::kLidar:
      return "lidar";
    case Method::kLidarPaper:
      return "lidar-paper";
    case Method::kVisual:
      return "visual";
    case Method::kVisualOrb:
      return "visual-orb";
    case Method::kLidarIns:
      return "lidar-ins";
    case Method::kFederated:
      return "federated";
    case Method::kFederatedPaper:
      return "federated-paper";
    case Method::kFederatedClassic:
      return "federated-classic";
    case Method::kFederatedAdaptive:
      return "federated-adaptive";
    case Method::kCentralized:
      return "centralized";
    case Method::kOdometryIns:
      return "odom-ins";
    case Method::kOdometryGnssIns:
      return "odom-gnss-ins";
  }
  return "unknown";
}

std::vector<Method> all_methods() {
  return {Method::kIns,
          Method::kLidar,
          Method::kLidarPaper,
          Method::kVisual,
          Method::kVisualOrb,
          Method::kLidarIns,
          Method::kFederated,
          Method::kFederatedPaper,
          Method::kFederatedClassic,
          Method::kFederatedAdaptive,
          Method::kCentralized,
          Method::kOdometryIns,
          Method::kOdometryGnssIns};
}

std::vector<Method> parse_methods(const std::string& list) {
  if (list == "all") return all_methods();
  std::vector<Method> methods;
  std::stringstream stream(list);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name.empty()) continue;
    const auto all = all_methods();
    const auto it = std::find_if(all.begin(), all.end(), [&](Method m) { return to_string(m) == name; });
    if (it == all.end()) {
      std::string valid;
      for (Method m : all) valid += (valid.empty() ? "" : ", ") + to_string(m);
      throw Error("unknown method '" + name + "' (valid: all, " + valid + ")");
    }
    if (std::find(methods.begin(), methods.end(), *it) == methods.end()) methods.push_back(*it);
  }
  if (methods.empty()) throw Error("empty method list");
  return methods;
}

bool uses_paper_lidar(Method method) { return method == Method::kLidarPaper || method == Method::kFederatedPaper; }

bool needs_lidar(Method method) {
  return method == Method::kLidar || method == Method::kLidarPaper || method == Method::kLidarIns;
}

bool needs_camera(Method method) { return method == Method::kVisual || method == Method::kVisualOrb; }

bool is_filter(Method method) {
  return method == Method::kLidarIns || method == Method::kFederated || method == Method::kFederatedPaper ||
         method == Method::kFederatedClassic || method == Method::kFederatedAdaptive ||
         method == Method::kCentralized || method == Method::kOdometryIns || method == Method::kOdometryGnssIns;
}

}  // namespace fednav::pipeline
