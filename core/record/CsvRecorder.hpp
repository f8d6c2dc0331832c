#pragma once
// Writes engine samples as CSV (one header line with units in the column names, numbers
// only, so pandas and PlotJuggler read it without options) plus a JSON sidecar
// (<file>.json) describing the run. Whole lines are buffered and written at flush(), so a
// killed process leaves a readable file that ends on a complete line.
#include <cstdio>
#include <string>

#include "engine/Sample.hpp"

namespace wb::record {

struct RunInfo {
  std::string robot, link, controller;
  double period = 0;  ///< s
  int dof = 0;
};

class CsvRecorder {
 public:
  CsvRecorder() = default;
  ~CsvRecorder() { close(); }
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  /// Create the CSV and its sidecar. False with `error` naming the file and the reason.
  bool open(const std::string& path, const RunInfo& info, std::string& error);
  void write(const engine::CycleSample& s);
  /// Hand the buffered lines to the operating system.
  void flush();
  void close();
  bool isOpen() const { return f_ != nullptr; }
  std::uint64_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

  static std::string header(int dof);

 private:
  std::FILE* f_ = nullptr;
  std::string path_, buffer_;
  int dof_ = 0;
  std::uint64_t rows_ = 0;
};

}  // namespace wb::record
