#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/dataset_csv.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/imu_csv.hpp>
#include <fednav/io/text_table.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fednav::io {
namespace {

using ::testing::HasSubstr;

template <class T>
std::vector<T> walk(const SampleSeries<T>& series) {
  std::vector<T> out;
  const auto reader = series.reader();
  while (auto sample = reader->next()) out.push_back(*sample);
  return out;
}

std::vector<ImuSample> some_imu(std::size_t n) {
  std::vector<ImuSample> samples(n);
  for (std::size_t k = 0; k < n; ++k) {
    samples[k].time = 10.0 + 0.005 * static_cast<double>(k);
    samples[k].angular_velocity = {0.001 * static_cast<double>(k), -0.5, 0.25};
    samples[k].specific_force = {0.1, 0.2 * static_cast<double>(k % 7), 9.81};
  }
  return samples;
}

TEST(SampleSeries, InMemory) {
  const SampleSeries<ImuSample> empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_FALSE(empty.first());
  EXPECT_TRUE(walk(empty).empty());

  const std::vector<ImuSample> samples = some_imu(5);
  const SampleSeries series(samples);
  EXPECT_EQ(series.size(), 5u);
  EXPECT_DOUBLE_EQ(series.first_time(), 10.0);
  EXPECT_DOUBLE_EQ(series.last_time(), 10.02);
  ASSERT_EQ(walk(series).size(), 5u);
  EXPECT_EQ(walk(series)[3].specific_force, samples[3].specific_force);
  EXPECT_EQ(series.all().size(), 5u);
  const std::vector<ImuSample> middle = samples_between(series, 10.005, 10.015);
  ASSERT_EQ(middle.size(), 3u);
  EXPECT_DOUBLE_EQ(middle.front().time, 10.005);
  EXPECT_DOUBLE_EQ(middle.back().time, 10.015);
}

TEST(SampleSeries, ImuFileReadAtEachPassAsReadWhole) {
  const std::string path = test::scratch_dir("sample_series") + "/imu.csv";
  write_imu_csv(path, some_imu(1000));
  const std::vector<ImuSample> whole = read_imu_csv(path);
  const SampleSeries<ImuSample> series = open_imu_csv(path);
  EXPECT_EQ(series.size(), whole.size());
  EXPECT_DOUBLE_EQ(series.first_time(), whole.front().time);
  EXPECT_DOUBLE_EQ(series.last_time(), whole.back().time);
  for (int pass = 0; pass < 2; ++pass) {  // every pass starts from the first line again
    const std::vector<ImuSample> streamed = walk(series);
    ASSERT_EQ(streamed.size(), whole.size());
    for (std::size_t k = 0; k < whole.size(); ++k) {
      EXPECT_EQ(streamed[k].time, whole[k].time);
      EXPECT_EQ(streamed[k].angular_velocity, whole[k].angular_velocity);
      EXPECT_EQ(streamed[k].specific_force, whole[k].specific_force);
    }
  }
  // the file is read when walked: a series opened on it sees what is there then
  std::filesystem::remove(path);
  EXPECT_THROW((void)series.reader(), FileError);
}

TEST(SampleSeries, AllIsReadOnceAndHeld) {
  const std::string path = test::scratch_dir("sample_series_all") + "/groundtruth.csv";
  std::vector<NavState> states(20);
  for (std::size_t k = 0; k < states.size(); ++k) {
    states[k].time = 1.0 + 0.1 * static_cast<double>(k);
    states[k].T_world_body = SE3(SO3::exp({0.0, 0.0, 0.05 * static_cast<double>(k)}), {1.0 * k, 2.0, 0.5});
    states[k].v_world = {0.3, 0.0, 0.0};
  }
  write_groundtruth_csv(path, states);
  const SampleSeries<NavState> series = open_groundtruth_csv(path);
  const SampleSeries<NavState> copy = series;
  ASSERT_EQ(copy.all().size(), 20u);
  EXPECT_NEAR(series.all()[7].T_world_body.translation().x(), 7.0, 1e-12);
  std::filesystem::remove(path);
  EXPECT_EQ(walk(series).size(), 20u);  // held now: passes come from memory
  EXPECT_EQ(series.first()->time, states.front().time);
}

TEST(SampleSeries, BadLinesAreFoundAtOpen) {
  const std::string dir = test::scratch_dir("sample_series_bad");
  const auto error_of = [&dir](const std::string& name, const std::string& text, auto open) -> std::string {
    test::write_bytes(dir + "/" + name, text);
    try {
      (void)open(dir + "/" + name);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  const std::string good = "1000,0,0,0,0,0,9.8\n2000,0,0,0,0,0,9.8\n";
  EXPECT_THAT(error_of("a.csv", good + "3000,0,0,0,0,nan,9.8\n", open_imu_csv), HasSubstr("a.csv:3: field 6"));
  EXPECT_THAT(error_of("b.csv", good + "1500,0,0,0,0,0,9.8\n", open_imu_csv),
              HasSubstr("b.csv:3: timestamp 1500 goes back in time"));
  EXPECT_THAT(error_of("c.csv", "# only a header\n", open_imu_csv), HasSubstr("c.csv: no IMU samples"));
  EXPECT_THAT(error_of("d.csv", "1,0,0,0,1,0,0,0,0,0,0\n2,0,0,0,0,0,0,0,0,0,0\n", open_groundtruth_csv),
              HasSubstr("d.csv:2: quaternion"));
  EXPECT_THAT(error_of("e.csv", "1,1,2,3\n1,1,2,3\n", open_mag_csv), HasSubstr("e.csv:2: timestamp 1 repeats"));
  EXPECT_TRUE(open_mag_csv((test::write_bytes(dir + "/f.csv", "#\n"), dir + "/f.csv")).empty());
  EXPECT_THROW((void)open_imu_csv(dir + "/missing.csv"), FileError);
}

TEST(NumericTableReader, ReadsTheRowsTheWholeTextParserReads) {
  const std::string text = "# header\n\n1, 2.5 ,3\n  # indented comment\n4\t5 6\r\n7,8,9";
  const std::string path = test::scratch_dir("table_reader") + "/t.txt";
  test::write_bytes(path, text);
  const std::vector<TableRow> whole = parse_numeric_table(text, path);
  NumericTableReader reader(path);
  TableRow row;
  for (const TableRow& expected : whole) {
    ASSERT_TRUE(reader.next(row));
    EXPECT_EQ(row.line, expected.line);
    EXPECT_EQ(row.values, expected.values);
    EXPECT_EQ(row.first, expected.first);
  }
  EXPECT_FALSE(reader.next(row));
  EXPECT_EQ(whole.size(), 3u);
}

}  // namespace
}  // namespace fednav::io
