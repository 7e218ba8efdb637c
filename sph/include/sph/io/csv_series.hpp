#pragma once
/// Time series as CSV: one row per output time, the first column being the time.
///
/// Format: optional comment lines starting with '#', one header line with the column names, then
/// rows of numbers written with "%.17g" (they read back bit-identical, so a restart reproduces them).
/// Every row is flushed as it is written, so a crashed run keeps all rows written before the crash.
#include <sph/io/fields.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sph::io {

class CsvSeries {
 public:
  /// Create (or truncate) `path`; write `comments` as "# ..." lines, then the header. Column names
  /// must be non-empty, unique, and free of ',', '"', '#' at the start, and line breaks.
  CsvSeries(std::filesystem::path path, std::vector<std::string> columns,
            const std::vector<std::string>& comments = {});

  /// Reopen an existing series to continue a run restarted at `restart_time`: rows whose time (first
  /// column) is greater than `restart_time` are removed (the file is rewritten atomically), comments
  /// are kept, and later rows append. The header must list exactly `columns`.
  static CsvSeries reopen(std::filesystem::path path, std::vector<std::string> columns, double restart_time);

  /// Append one row; its size must equal the number of columns. Flushed before returning.
  void append(const std::vector<double>& row);

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  struct Reopen {};
  CsvSeries(Reopen, std::filesystem::path path, std::vector<std::string> columns);

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

/// A CSV file read back: one vector per column, in header order.
struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  /// The column called `name`; throws IoError listing the columns if there is none.
  const std::vector<double>& column(std::string_view name) const;
};

/// Read a CSV file: lines starting with '#' and blank lines are skipped, the first other line is the
/// header. A row with the wrong number of fields or a field that is not a number throws IoError
/// naming the file and the line.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace sph::io
