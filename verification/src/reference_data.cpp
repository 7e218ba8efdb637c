#include "reference_data.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sph::verify {

std::filesystem::path repository_path(const std::filesystem::path& p) {
  return p.is_absolute() ? p : std::filesystem::path(SPH_SOURCE_DIR) / p;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

std::size_t column_index(const ReferenceTable& t, const std::string& column) {
  for (std::size_t k = 0; k < t.columns.size(); ++k)
    if (t.columns[k] == column) return k;
  throw std::runtime_error(fmt::format("{}: no column '{}' (columns: {})", t.file.string(), column,
                                       fmt::join(t.columns, ", ")));
}
}  // namespace

ReferenceTable read_reference(const std::filesystem::path& file) {
  ReferenceTable t;
  t.file = repository_path(file);
  std::ifstream in(t.file);
  if (!in) throw std::runtime_error(fmt::format("reference data file not found: {}", t.file.string()));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      t.header.push_back(line);
      continue;
    }
    auto cells = split(line);
    if (t.columns.empty()) {
      t.columns = std::move(cells);
      continue;
    }
    if (cells.size() != t.columns.size())
      throw std::runtime_error(fmt::format("{}: row '{}' has {} values, header has {}", t.file.string(), line,
                                           cells.size(), t.columns.size()));
    t.rows.push_back(std::move(cells));
  }
  if (t.columns.empty()) throw std::runtime_error(fmt::format("{}: no header row", t.file.string()));
  return t;
}

std::vector<double> ReferenceTable::numbers(const std::string& column) const {
  const auto k = column_index(*this, column);
  std::vector<double> out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(rows[r][k], &used));
      if (used != rows[r][k].size()) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw std::runtime_error(
          fmt::format("{}: row {} column '{}' is not a number: '{}'", file.string(), r + 1, column, rows[r][k]));
    }
  }
  return out;
}

std::vector<std::string> ReferenceTable::strings(const std::string& column) const {
  const auto k = column_index(*this, column);
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(r[k]);
  return out;
}

ReferenceTable ReferenceTable::where(const std::string& column, const std::string& value) const {
  const auto k = column_index(*this, column);
  ReferenceTable t = *this;
  t.rows.clear();
  for (const auto& r : rows)
    if (r[k] == value) t.rows.push_back(r);
  return t;
}

}  // namespace sph::verify
