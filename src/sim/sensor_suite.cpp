#include <fednav/sim/sensor_suite.hpp>

namespace fednav::sim {

SensorSuite default_sensor_suite() {
  SensorSuite s;
  s.camera.rate_hz = 30.0;
  s.camera.width = 640;
  s.camera.height = 480;
  s.camera.fx = s.camera.fy = 460.0;
  s.camera.cx = 319.5;
  s.camera.cy = 239.5;
  s.camera.distortion = {-0.12, 0.02, 0.0005, -0.0003};
  s.camera.line_delay = 30e-6;  // rolling shutter: 14.4 ms readout, as a USB VGA camera (docs/sim.md)
  Eigen::Matrix3d R_body_camera;
  R_body_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  s.camera.T_body_sensor = SE3(SO3(R_body_camera), Eigen::Vector3d(0.12, 0.0, 0.20));
  s.lidar.T_body_sensor = SE3(SO3(), Eigen::Vector3d(0.0, 0.0, 0.45));
  return s;
}

io::SensorsInfo describe(const SensorSuite& s) {
  io::SensorsInfo info;
  if (s.use_imu) {
    io::ImuInfo i;
    i.rate_hz = s.imu.rate_hz;
    i.model = "InvenSense MPU-9250 (PS-MPU-9250A-01 rev 1.1), simulated";
    i.gravity = s.imu.gravity;
    i.gyroscope_noise_density = s.imu.gyro.noise_density;
    i.gyroscope_random_walk = s.imu.gyro.random_walk;
    i.gyroscope_bias_instability = s.imu.gyro.bias_instability;
    i.accelerometer_noise_density = s.imu.accel.noise_density;
    i.accelerometer_random_walk = s.imu.accel.random_walk;
    i.accelerometer_bias_instability = s.imu.accel.bias_instability;
    info.imu = i;
  }
  if (s.use_mag) info.mag = io::MagInfo{s.mag.rate_hz, SE3(), s.mag.noise_sigma};
  if (s.use_camera) info.camera = s.camera;
  if (s.use_lidar) info.lidar = s.lidar;
  return info;
}

void apply(const io::SensorsInfo& info, SensorSuite& s) {
  s.use_imu = info.imu.has_value();
  s.use_mag = info.mag.has_value();
  s.use_camera = info.camera.has_value();
  s.use_lidar = info.lidar.has_value();
  if (info.imu) {
    s.imu.rate_hz = info.imu->rate_hz;
    s.imu.gravity = info.imu->gravity;
    s.imu.gyro.noise_density = info.imu->gyroscope_noise_density;
    s.imu.gyro.random_walk = info.imu->gyroscope_random_walk;
    s.imu.gyro.bias_instability = info.imu->gyroscope_bias_instability;
    s.imu.accel.noise_density = info.imu->accelerometer_noise_density;
    s.imu.accel.random_walk = info.imu->accelerometer_random_walk;
    s.imu.accel.bias_instability = info.imu->accelerometer_bias_instability;
  }
  if (info.mag) {
    s.mag.rate_hz = info.mag->rate_hz;
    s.mag.noise_sigma = info.mag->noise_sigma;
  }
  if (info.camera) s.camera = *info.camera;
  if (info.lidar) s.lidar = *info.lidar;
}

}  // namespace fednav::sim
