// A complete program around the streaming navigator: replays a dataset folder (fednav or EuRoC
// layout) message by message, as a robot's drivers would deliver them, and prints the fused pose
// and each sensor's health once per second.
//
//     navigate DATASET_DIR
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/navigator.hpp>
#include <fednav/pipeline/run.hpp>

#include <cstdio>
#include <variant>

namespace {

void print(const fednav::pipeline::NavigatorOutput& out) {
  const Eigen::Vector3d p = out.state.T_world_body.translation();
  std::printf("t %8.2f s  p (%7.3f, %7.3f, %6.3f) m ", out.time, p.x(), p.y(), p.z());
  for (fednav::pipeline::Sensor sensor : fednav::pipeline::kAllSensors) {
    std::printf(" %s %s", fednav::pipeline::to_string(sensor),
                fednav::pipeline::to_string(out.health[fednav::pipeline::index(sensor)].state));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DATASET_DIR\n", argv[0]);
    return 2;
  }
  try {
    const fednav::io::Dataset dataset = fednav::io::Dataset::open(argv[1]);
    // The start: static alignment on the first still seconds of the IMU.
    const fednav::pipeline::InitialState init = fednav::pipeline::initial_state(dataset);

    fednav::pipeline::NavigatorConfig config;  // the defaults: the hybrid federated filter
    config.use_lidar = dataset.sensors().lidar.has_value();
    config.use_camera = dataset.sensors().camera.has_value();
    fednav::pipeline::Navigator navigator(config, fednav::pipeline::sensor_rig(dataset), {init.state});

    double next_print = init.state.time;
    navigator.set_output([&](const fednav::pipeline::NavigatorOutput& out) {
      if (out.time < next_print) return;
      print(out);
      next_print = out.time + 1.0;
    });
    fednav::io::DatasetStream stream = dataset.stream();
    while (auto m = stream.next()) {
      std::visit(
          [&](auto& measurement) {
            if (measurement.time > init.state.time) (void)navigator.add(std::move(measurement));
          },
          *m);
    }
    navigator.flush();
    print(navigator.latest());
    return 0;
  } catch (const fednav::Error& e) {
    std::fprintf(stderr, "navigate: %s\n", e.what());
    return 1;
  }
}
