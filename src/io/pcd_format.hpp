#pragma once
// The PCD file format, read by our own code (header, DATA ascii, binary and binary_compressed): PCL's
// readers trust their input and crash on malformed files (fuzz_pcd found crashes in the ASCII reader
// and, through header lines PCL parses differently from us, in the binary one). PCL still writes.
// Format reference: PCL's "The PCD (Point Cloud Data) file format" (VERSION 0.7).

#include <fednav/cloud/point_cloud.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace fednav::io::pcd {

/// One FIELDS entry with its SIZE, TYPE ('F', 'I' or 'U') and COUNT.
struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  ///< byte offset in a packed binary record
};

/// `v` as a float; beyond float's range it becomes ±inf (a plain cast would be undefined).
[[nodiscard]] inline float to_float(double v) {
  if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
    return std::signbit(v) ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
  }
  return static_cast<float>(v);
}

/// A checked PCD header.
struct Header {
  std::vector<Field> fields;
  unsigned long long width = 0, height = 1, points = 0;
  std::string data;                   ///< "ascii", "binary" or "binary_compressed"
  std::size_t data_offset = 0;        ///< first byte after the DATA line
  std::size_t data_line = 0;          ///< 1-based line number of the DATA line
  std::size_t point_step = 0;         ///< bytes of one packed binary record (sum of SIZE x COUNT)
  std::size_t values_per_record = 0;  ///< numbers in one ASCII record (sum of COUNT)
};

/// Parses and checks the header of the file bytes `bytes` (`path` names it in errors): known keys,
/// FIELDS/SIZE/TYPE/COUNT of one length, supported SIZE/TYPE pairs, x y z present, POINTS equal to
/// WIDTH x HEIGHT, bounded record size and point count, and for binary kinds that the data is all
/// there (binary: points x record size bytes; binary_compressed: block sizes consistent with the
/// file and with points x record size). Throws FileError naming the file and the header line.
[[nodiscard]] Header parse_header(const std::string& bytes, const std::string& path);

/// The records of `DATA ascii`: one line per point with `values_per_record` numbers (blank lines
/// skipped); F values accept nan/inf like PCL and are rounded to their SIZE; I/U values must be
/// integers in their type's range. Non-finite points are kept (read_cloud_file drops them, as for
/// binary files). Throws ParseError naming the file and line of a bad record.
[[nodiscard]] cloud::PointCloud parse_ascii(std::string_view data, const Header& header, const std::string& path);

/// The data of `DATA binary` (packed little-endian records of `point_step` bytes) or
/// `DATA binary_compressed` (two uint32 sizes, then LZF-compressed data laid out field by field:
/// all points' values of the first field, then of the second, ...). Non-finite points are kept.
/// Throws FileError when the compressed block does not decompress to points x point_step bytes.
[[nodiscard]] cloud::PointCloud parse_binary(std::string_view data, const Header& header, const std::string& path);

/// LZF decompression (the format of liblzf, used by PCL's binary_compressed): literal runs
/// (control byte < 32: copy control + 1 bytes) and back references (length control >> 5, plus the
/// next byte when it is 7, plus 2; distance ((control & 31) << 8) + next byte + 1). Returns false
/// when the input is malformed (a run or reference leaving the input or output, or the output not
/// exactly `out.size()` bytes).
[[nodiscard]] bool lzf_decompress(std::string_view in, std::vector<std::uint8_t>& out);

}  // namespace fednav::io::pcd
