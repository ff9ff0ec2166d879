#pragma once
/// @file
/// The body's rotation between two times from the gyroscope alone: the rotation prior that aids
/// the visual odometry between two camera frames (a forward-looking camera cannot tell a small yaw
/// from a sideways step; the gyro can).

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/so3.hpp>

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace fednav::ins {

/// R_b(t0)_b(t1): the product of exp((ω − bias) dt) over the samples in [t0, t1], the rate held
/// from each sample to the next (zero-order hold, as the strapdown's attitude update), the first and
/// last intervals cut at t0 and t1. `imu` must be sorted by time. nullopt when [t0, t1] is not
/// covered by the samples (t0 before the first or t1 after the last), when a gap between samples
/// in it exceeds `max_gap` seconds, or when t1 < t0.
[[nodiscard]] std::optional<SO3> integrate_gyro(const std::vector<ImuSample>& imu, Time t0, Time t1,
                                                const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero(),
                                                double max_gap = 0.05);

}  // namespace fednav::ins
