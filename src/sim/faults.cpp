#include <fednav/core/error.hpp>
#include <fednav/sim/faults.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

namespace fednav::sim {
namespace {

const std::pair<FaultKind, const char*> kNames[] = {{FaultKind::camera_blackout, "camera-blackout"},
                                                    {FaultKind::camera_freeze, "camera-freeze"},
                                                    {FaultKind::lidar_dropout, "lidar-dropout"},
                                                    {FaultKind::imu_gap, "imu-gap"}};

double number(const std::string& text, const std::string& item, const char* what) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < 0.0) {
    throw Error("--faults: '" + item + "': " + what + " '" + text + "' is not a non-negative number of seconds");
  }
  return v;
}

}  // namespace

std::string fault_name(FaultKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "unknown";
}

std::vector<Fault> parse_faults(const std::string& list) {
  std::vector<Fault> faults;
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    std::vector<std::string> parts;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ':')) parts.push_back(field);
    if (parts.size() != 3) throw Error("--faults: '" + item + "': expected kind:start:duration");
    Fault fault;
    bool known = false;
    for (const auto& [k, name] : kNames) {
      if (parts[0] == name) fault.kind = k, known = true;
    }
    if (!known) {
      throw Error("--faults: '" + item + "': unknown kind '" + parts[0] +
                  "' (camera-blackout, camera-freeze, lidar-dropout, imu-gap)");
    }
    fault.start = number(parts[1], item, "start");
    fault.duration = number(parts[2], item, "duration");
    if (fault.duration <= 0.0) throw Error("--faults: '" + item + "': the duration must be positive");
    faults.push_back(fault);
  }
  return faults;
}

bool fault_active(const std::vector<Fault>& faults, FaultKind kind, Time t) {
  for (const Fault& f : faults) {
    if (f.kind == kind && t >= f.start && t < f.start + f.duration) return true;
  }
  return false;
}

}  // namespace fednav::sim
