// ASCII PCD read by our own code: same cloud as the binary path, NaN points handled the same way,
// malformed records refused with the file and line named, the fuzzer's crash inputs refused.
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fednav::io {
namespace {

const std::string kHeader =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity ring t\n"
    "SIZE 4 4 4 4 2 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n"
    "DATA ascii\n";  // 11 lines: the first record is on line 12

cloud::PointCloud three_points() {
  cloud::PointCloud c;
  c.points = {{1.5, -2.25, 3.1}, {0.1, 0.2, 0.3}, {-40.7, 12.0, 1e-3}};
  c.intensities = {0.5f, 7.f, 255.f};
  c.rings = {0, 15, 7};
  c.times = {0.f, 0.05f, 0.0999f};
  return c;
}

/// The error read_cloud_file throws for `bytes` written to `dir`/`name`.
std::string error_of(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  test::write_bytes(path, bytes);
  try {
    (void)read_cloud_file(path);
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for " << name;
  return "";
}

TEST(PcdAscii, SameCloudAsTheBinaryPathFloatsRoundedAlike) {
  const std::string dir = test::scratch_dir("pcd_ascii_same");
  write_cloud(dir + "/b.pcd", three_points());
  test::write_bytes(dir + "/a.pcd",
                    kHeader + "1.5 -2.25 3.1 0.5 0 0\n\n0.1 0.2 0.3 7 15 0.05\r\n-40.7\t12 +1e-3 255 7 0.0999\n");
  const CloudReadResult a = read_cloud_file(dir + "/a.pcd");
  const CloudReadResult b = read_cloud_file(dir + "/b.pcd");
  ASSERT_EQ(a.cloud.size(), 3u);
  ASSERT_EQ(b.cloud.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.cloud.points[i], b.cloud.points[i]) << i;  // both hold the float value, exactly
    EXPECT_EQ(a.cloud.intensities[i], b.cloud.intensities[i]);
    EXPECT_EQ(a.cloud.rings[i], b.cloud.rings[i]);
    EXPECT_EQ(a.cloud.times[i], b.cloud.times[i]);
  }
  EXPECT_EQ(a.cloud.points[0].z(), static_cast<double>(3.1f));
}

TEST(PcdAscii, NanPointsAreKeptByReadPcdAndDroppedByReadCloudFileLikeBinary) {
  const std::string dir = test::scratch_dir("pcd_ascii_nan");
  cloud::PointCloud c = three_points();
  c.points[1] = {std::nan(""), std::nan(""), std::nan("")};
  write_cloud(dir + "/b.pcd", c);
  test::write_bytes(dir + "/a.pcd",
                    kHeader + "1.5 -2.25 3.1 0.5 0 0\nnan NaN -nan 7 15 0.05\n-40.7 12 1e-3 255 7 inf\n");
  EXPECT_EQ(read_pcd(dir + "/a.pcd").size(), 3u);
  EXPECT_EQ(read_pcd(dir + "/b.pcd").size(), 3u);
  const CloudReadResult a = read_cloud_file(dir + "/a.pcd");
  const CloudReadResult b = read_cloud_file(dir + "/b.pcd");
  EXPECT_EQ(a.dropped_non_finite, 1u);
  EXPECT_EQ(b.dropped_non_finite, 1u);
  ASSERT_EQ(a.cloud.size(), 2u);
  EXPECT_EQ(a.cloud.rings[1], 7);
  EXPECT_TRUE(std::isinf(a.cloud.times[1]));  // only x y z decide whether a point is kept
}

TEST(PcdAscii, IntegerFieldsAndCountAboveOne) {
  const std::string dir = test::scratch_dir("pcd_ascii_int");
  test::write_bytes(dir + "/a.pcd",
                    "VERSION 0.7\nFIELDS x y z rgb normal ring\nSIZE 8 8 8 4 4 1\nTYPE F F F U F I\nCOUNT 1 1 1 1 3 1\n"
                    "WIDTH 2\nHEIGHT 1\nDATA ascii\n1 2 3 4294967295 0 0 1 3\n4 5 6 0 1 0 0 127\n");
  const cloud::PointCloud c = read_cloud(dir + "/a.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.rings[0], 3);
  EXPECT_EQ(c.rings[1], 127);
  EXPECT_DOUBLE_EQ(c.points[1].x(), 4.0);
  EXPECT_FALSE(c.has_intensity());
}

TEST(PcdAscii, MalformedRecordsNameTheFileAndLine) {
  const std::string dir = test::scratch_dir("pcd_ascii_bad");
  const auto line_of = [&](const std::string& name, const std::string& records) {
    const std::string path = dir + "/" + name;
    test::write_bytes(path, kHeader + records);
    try {
      (void)read_cloud_file(path);
    } catch (const ParseError& e) {
      EXPECT_EQ(e.path(), path + ":" + std::to_string(e.line()));
      return e.line();
    }
    ADD_FAILURE() << "no ParseError for " << name;
    return std::size_t{0};
  };
  EXPECT_EQ(line_of("word.pcd", "1 2 3 0 0 0\n1 2 x3 0 0 0\n1 2 3 0 0 0\n"), 13u);
  EXPECT_EQ(line_of("short.pcd", "1 2 3 0 0 0\n1 2 3 0 0 0\n1 2 3 0 0\n"), 14u);
  EXPECT_EQ(line_of("long.pcd", "1 2 3 0 0 0 9\n"), 12u);
  EXPECT_EQ(line_of("extra.pcd", "1 2 3 0 0 0\n1 2 3 0 0 0\n1 2 3 0 0 0\n\n1 2 3 0 0 0\n"), 16u);
  EXPECT_EQ(line_of("u2.pcd", "1 2 3 0 65536 0\n1 2 3 0 0 0\n1 2 3 0 0 0\n"), 12u);
  EXPECT_EQ(line_of("neg.pcd", "1 2 3 0 -1 0\n1 2 3 0 0 0\n1 2 3 0 0 0\n"), 12u);
  EXPECT_EQ(line_of("frac.pcd", "1 2 3 0 1.5 0\n1 2 3 0 0 0\n1 2 3 0 0 0\n"), 12u);
  EXPECT_EQ(line_of("huge.pcd", "1 2 3 0 1 1e999\n1 2 3 0 0 0\n1 2 3 0 0 0\n"), 12u);
  EXPECT_EQ(line_of("nul.pcd", std::string("1 2 3\0 0 0 0\n", 14)), 12u);
  EXPECT_NE(error_of(dir, "few.pcd", kHeader + "1 2 3 0 0 0\n").find("truncated"), std::string::npos);
}

TEST(PcdAscii, MalformedHeadersAreRefusedWithTheLine) {
  const std::string dir = test::scratch_dir("pcd_ascii_header");
  EXPECT_NE(error_of(dir, "w.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1@VIEWPOINT\nDATA ascii\n1 2 3\n")
                .find("header line 4"),
            std::string::npos);
  EXPECT_NE(error_of(dir, "t.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F G\nWIDTH 1\nDATA ascii\n1 2 3\n").find("TYPE"),
            std::string::npos);
  EXPECT_NE(error_of(dir, "p.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 3\nDATA ascii\n1 2 3\n")
                .find("POINTS"),
            std::string::npos);
  EXPECT_NE(error_of(dir, "n.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n").find("x, y, z"),
            std::string::npos);
  EXPECT_NE(error_of(dir, "d.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA text\n1 2 3\n").find("DATA"),
            std::string::npos);
  EXPECT_NE(error_of(dir, "f.pcd", "FIELDS x y z\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n")
                .find("twice"),
            std::string::npos);
}

TEST(PcdBinary, CorruptCompressedBlocksAreRefused) {
  const std::string dir = test::scratch_dir("pcd_binary_corrupt");
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
      "DATA binary_compressed\n";
  const auto sizes = [](std::uint32_t compressed, std::uint32_t uncompressed) {
    std::string s(8, '\0');
    std::memcpy(s.data(), &compressed, 4);
    std::memcpy(s.data() + 4, &uncompressed, 4);
    return s;
  };
  // A literal run of 24 bytes: a valid block of 2 points.
  const std::string literal = std::string(1, '\x17') + std::string(24, '\0');
  test::write_bytes(dir + "/ok.pcd", header + sizes(25, 24) + literal);
  EXPECT_EQ(read_pcd(dir + "/ok.pcd").size(), 2u);
  // Back reference before the start of the output.
  EXPECT_NE(error_of(dir, "ref.pcd", header + sizes(2, 24) + "\x20\x05").find("decompress"), std::string::npos);
  // Decompresses to fewer bytes than declared.
  EXPECT_NE(error_of(dir, "short.pcd", header + sizes(9, 24) + "\x07" + std::string(8, '\0')).find("decompress"),
            std::string::npos);
  // Sizes that disagree with the header or the file.
  EXPECT_NE(error_of(dir, "size.pcd", header + sizes(25, 23) + literal).find("uncompressed size"), std::string::npos);
  EXPECT_NE(error_of(dir, "long.pcd", header + sizes(26, 24) + literal).find("truncated"), std::string::npos);
  // A ratio LZF cannot reach: a tiny file must not make us allocate gigabytes.
  const std::string big_header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 300000000\nDATA binary_compressed\n";
  EXPECT_NE(error_of(dir, "bomb.pcd", big_header + sizes(25, 3600000000u) + literal).find("cannot hold"),
            std::string::npos);
}

TEST(PcdAscii, FuzzerCrashInputsAreRefusedNotCrashes) {
  const std::filesystem::path corpus = std::filesystem::path(__FILE__).parent_path() / "../../fuzz/corpus/pcd";
  for (const char* name : {"ascii_junk_crash.pcd", "ascii_pcl_crash_open.pcd", "binary_pcl_header_crash.pcd"}) {
    const std::filesystem::path path = corpus / name;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "seed missing: " << path;
    EXPECT_THROW((void)read_cloud_file(path.string()), FileError) << name;
  }
}

}  // namespace
}  // namespace fednav::io
