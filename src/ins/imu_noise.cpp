#include <fednav/ins/imu_noise.hpp>

namespace fednav::ins {

ImuNoise euroc_adis16448_noise() {
  // EuRoC mav0/imu0/sensor.yaml (../shared/data/imu/euroc_V1_01_easy/imu0_sensor.yaml).
  ImuNoise noise;
  noise.gyro_noise_density = 1.6968e-4;
  noise.gyro_bias_random_walk = 1.9393e-5;
  noise.accel_noise_density = 2.0e-3;
  noise.accel_bias_random_walk = 3.0e-3;
  return noise;
}

}  // namespace fednav::ins
