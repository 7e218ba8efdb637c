#pragma once
/// Reading reference data files: CSV with '#' provenance lines, one header row, then values.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sph::verify {

struct ReferenceTable {
  std::filesystem::path file;
  std::vector<std::string> header;  ///< '#' lines (source, units, tolerance)
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  /// Column as numbers; a value that is not a number is an error naming the file, row and column.
  std::vector<double> numbers(const std::string& column) const;
  std::vector<std::string> strings(const std::string& column) const;
  /// Rows where `column` equals `value`.
  ReferenceTable where(const std::string& column, const std::string& value) const;
};

/// Read a reference CSV; a relative path is taken from the repository root.
ReferenceTable read_reference(const std::filesystem::path& file);

/// Resolve a path from a case file: absolute as is, relative from the repository root.
std::filesystem::path repository_path(const std::filesystem::path& p);

}  // namespace sph::verify
