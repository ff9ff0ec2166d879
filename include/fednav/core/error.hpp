#pragma once
/// @file
/// The error type of fednav. Library code never exits the process: it throws `fednav::Error`
/// (bad input, with the file and the problem named) and the CLI turns it into a one-line message
/// and a non-zero exit code.

#include <stdexcept>
#include <string>

namespace fednav {

/// An error caused by input: a file, a field, a value. `what()` is a complete one-line message.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// An error about one input file: the message reads "<path>: <problem>".
class FileError : public Error {
 public:
  FileError(const std::string& path, const std::string& problem) : Error(path + ": " + problem), path_(path) {}
  /// The file the error is about.
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// An error about one line of an input file: "<path>:<line>: <problem>".
class ParseError : public FileError {
 public:
  ParseError(const std::string& path, std::size_t line, const std::string& problem)
      : FileError(path + ":" + std::to_string(line), problem), line_(line) {}
  /// 1-based line number.
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  std::size_t line_;
};

}  // namespace fednav
