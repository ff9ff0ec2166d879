#include <fednav/core/error.hpp>
#include <fednav/io/imu_csv.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fednav::io {
namespace {

using ::testing::HasSubstr;

std::string imu_error_of(const std::string& text) {
  try {
    (void)parse_imu_csv(text, "imu.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ImuCsv, ParsesAndRoundTrips) {
  const auto samples =
      parse_imu_csv("#timestamp,...\n\n1000000000,0.1,0.2,0.3,1,2,9.81\n1005000000,0,0,0,0,0,9.8\n", "imu.csv");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[0].time, 1.0);
  EXPECT_DOUBLE_EQ(samples[1].time, 1.005);
  EXPECT_EQ(samples[0].angular_velocity, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(samples[0].specific_force, Eigen::Vector3d(1, 2, 9.81));

  const std::string path = test::scratch_dir("imu_csv") + "/imu.csv";
  write_imu_csv(path, samples);
  const auto back = read_imu_csv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(to_nanoseconds(back[1].time), 1005000000);
  EXPECT_EQ(back[0].angular_velocity, samples[0].angular_velocity);
}

TEST(ImuCsv, BadInputNamesFileAndLine) {
  EXPECT_THAT(imu_error_of(""), HasSubstr("imu.csv: no IMU samples"));
  EXPECT_THAT(imu_error_of("1,2,3\n"), HasSubstr("imu.csv:1: expected 7 columns"));
  EXPECT_THAT(imu_error_of("#h\n1,0,0,0,0,0,nan\n"), HasSubstr("imu.csv:2: field 7"));
  EXPECT_THAT(imu_error_of("1,0,0,0,0,0,abc\n"), HasSubstr("'abc' is not a number"));
  EXPECT_THAT(imu_error_of("2,0,0,0,0,0,0\n1,0,0,0,0,0,0\n"), HasSubstr("imu.csv:2: timestamp 1 goes back in time"));
  EXPECT_THAT(imu_error_of("2,0,0,0,0,0,0\n2,0,0,0,0,0,0\n"), HasSubstr("imu.csv:2: duplicate timestamp"));
  EXPECT_THAT(imu_error_of("1.5,0,0,0,0,0,0\n"), HasSubstr("not an integer number of nanoseconds"));
  EXPECT_THROW((void)read_imu_csv("/nonexistent/imu.csv"), FileError);
}

TEST(ImuCsv, ReadsRealEurocLog) {
  FEDNAV_REQUIRE_SHARED_DATA("imu/euroc_V1_01_easy/imu0_data.csv");
  const auto samples = read_imu_csv(test::shared_data("imu/euroc_V1_01_easy/imu0_data.csv"));
  ASSERT_GT(samples.size(), 20000u);
  const double rate = static_cast<double>(samples.size() - 1) / (samples.back().time - samples.front().time);
  EXPECT_NEAR(rate, 200.0, 1.0);
  // At rest the accelerometer measures about g.
  EXPECT_NEAR(samples.front().specific_force.norm(), 9.81, 0.3);
}

}  // namespace
}  // namespace fednav::io
