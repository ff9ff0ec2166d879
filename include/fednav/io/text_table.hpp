#pragma once
/// @file
/// The line splitter shared by the text formats (CSV, TUM, KITTI): comment and blank lines skipped,
/// numbers parsed strictly, errors carrying the file and line.

#include <cstddef>
#include <fstream>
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

/// Parses one line of a numeric table into `row` (its values replaced, `first` viewing `line`).
/// Returns false for a comment or blank line; throws as parse_numeric_table does.
bool parse_numeric_line(std::string_view line, std::size_t line_number, const std::string& source, TableRow& row);

/// Reads a numeric table file one row at a time (the rules of parse_numeric_table), in the memory
/// of one line, for files too long to hold whole.
class NumericTableReader {
 public:
  /// Opens `path`; throws FileError when it cannot be opened.
  explicit NumericTableReader(std::string path);
  /// Reads the next data row into `row` (its `first` views this reader's line, valid until the next
  /// call); false at the end of the file. Throws ParseError for a bad field, FileError on a read error.
  bool next(TableRow& row);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::size_t line_number_ = 0;
};

/// Reads a whole file into a string; throws FileError when it cannot be read.
[[nodiscard]] std::string read_text_file(const std::string& path);

/// Parses a field as a signed 64-bit integer (EuRoC nanosecond timestamps); throws ParseError.
[[nodiscard]] long long parse_integer_field(std::string_view field, const std::string& source, std::size_t line);

}  // namespace fednav::io
