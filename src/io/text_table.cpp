#include <fednav/core/error.hpp>
#include <fednav/io/text_table.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fednav::io {
namespace {

bool is_separator(char c) { return c == ',' || c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

bool parse_numeric_line(std::string_view line, std::size_t line_number, const std::string& source, TableRow& row) {
  const std::size_t start = line.find_first_not_of(" \t\r");
  if (start == std::string_view::npos || line[start] == '#') return false;
  row.line = line_number;
  row.values.clear();
  row.first = {};
  std::size_t i = start;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_separator(line[j])) ++j;
    const std::string_view field = line.substr(i, j - i);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || ptr != field.data() + field.size()) {
      throw ParseError(
          source, line_number,
          "field " + std::to_string(row.values.size() + 1) + " '" + std::string(field) + "' is not a number");
    }
    if (!std::isfinite(value)) {
      throw ParseError(source, line_number, "field " + std::to_string(row.values.size() + 1) + " is not finite");
    }
    if (row.values.empty()) row.first = field;
    row.values.push_back(value);
    i = j;
  }
  return true;
}

std::vector<TableRow> parse_numeric_table(std::string_view text, const std::string& source) {
  std::vector<TableRow> rows;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  TableRow row;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (parse_numeric_line(line, line_number, source, row)) rows.push_back(row);
  }
  return rows;
}

NumericTableReader::NumericTableReader(std::string path) : path_(std::move(path)), in_(path_, std::ios::binary) {
  if (!in_) throw FileError(path_, "cannot open file");
}

bool NumericTableReader::next(TableRow& row) {
  while (std::getline(in_, line_)) {
    ++line_number_;
    if (parse_numeric_line(line_, line_number_, path_, row)) return true;
  }
  if (in_.bad()) throw FileError(path_, "read error");
  return false;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  return buffer.str();
}

long long parse_integer_field(std::string_view field, const std::string& source, std::size_t line) {
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || ptr != field.data() + field.size()) {
    throw ParseError(source, line, "timestamp '" + std::string(field) + "' is not an integer number of nanoseconds");
  }
  return value;
}

}  // namespace fednav::io
