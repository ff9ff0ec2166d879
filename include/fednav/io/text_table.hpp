#pragma once
/// @file
/// The line splitter shared by the text formats (CSV, TUM, KITTI): comment and blank lines skipped,
/// numbers parsed strictly, errors carrying the file and line.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fednav::io {

/// One data line of a numeric table.
struct TableRow {
  std::size_t line = 0;        ///< 1-based line number in the source
  std::vector<double> values;  ///< the parsed numbers
  std::string_view first;      ///< the first field as written (integer timestamps are parsed from it)
};

/// Splits `text` into numeric rows. Fields are separated by commas and/or white space; lines whose
/// first non-blank character is '#' and blank lines are skipped. Throws ParseError naming `source`
/// and the line when a field is not a finite number.
[[nodiscard]] std::vector<TableRow> parse_numeric_table(std::string_view text, const std::string& source);

/// Reads a whole file into a string; throws FileError when it cannot be read.
[[nodiscard]] std::string read_text_file(const std::string& path);

/// Parses a field as a signed 64-bit integer (EuRoC nanosecond timestamps); throws ParseError.
[[nodiscard]] long long parse_integer_field(std::string_view field, const std::string& source, std::size_t line);

}  // namespace fednav::io
