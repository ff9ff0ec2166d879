// libFuzzer target: the strict YAML config reader (io::ConfigMap over yaml-cpp): parsing, reading
// keys of every type, nested maps and lists, and the unknown-key check. Only fednav::Error may
// escape; anything else (a yaml-cpp exception included) crashes.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>

namespace {

void read_everything(fednav::io::ConfigMap& map, int depth) {
  for (const std::string& key : map.keys()) {
    try {
      double number = 0.0;
      map.read(key, number);
    } catch (const fednav::Error&) {
    }
    try {
      int integer = 0;
      map.read(key, integer);
    } catch (const fednav::Error&) {
    }
    try {
      bool flag = false;
      map.read(key, flag);
    } catch (const fednav::Error&) {
    }
    try {
      std::string text;
      map.read(key, text);
    } catch (const fednav::Error&) {
    }
    try {
      Eigen::Vector3d v;
      map.read(key, v);
    } catch (const fednav::Error&) {
    }
    try {
      std::vector<double> list;
      map.read(key, list);
    } catch (const fednav::Error&) {
    }
    if (depth < 4) {
      try {
        fednav::io::ConfigMap child = map.child(key);
        read_everything(child, depth + 1);
      } catch (const fednav::Error&) {
      }
      try {
        for (fednav::io::ConfigMap& item : map.children(key)) read_everything(item, depth + 1);
      } catch (const fednav::Error&) {
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    fednav::io::ConfigMap map = fednav::io::ConfigMap::parse(fednav::fuzz::as_text(data, size), "fuzz.yaml");
    read_everything(map, 0);
    map.reject_unknown_keys();
  } catch (const fednav::Error&) {
  }
  return 0;
}
