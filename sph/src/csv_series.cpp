#include <sph/io/csv_series.hpp>

#include "atomic_file.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

namespace sph::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& path, std::string_view message) {
  throw IoError(fmt::format("csv '{}': {}", path.string(), message));
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

void check_columns(const std::vector<std::string>& columns, const fs::path& path) {
  if (columns.empty()) fail(path, "a series needs at least one column");
  std::set<std::string> seen;
  for (const auto& c : columns) {
    if (c.empty() || c.front() == '#' || c.find_first_of(",\"\n\r") != std::string::npos || c.front() == ' ' ||
        c.back() == ' ')
      fail(path, fmt::format("column name '{}' must be non-empty, without ',', '\"', line breaks, a leading '#' "
                             "or surrounding spaces",
                             c));
    if (!seen.insert(c).second) fail(path, fmt::format("column name '{}' is used twice", c));
  }
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool is_skipped(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const auto comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

bool parse_number(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

/// Parse a data row of `expected` fields, or throw naming the file and line.
std::vector<double> parse_row(std::string_view line, std::size_t expected, const fs::path& path, std::size_t lineno) {
  const auto fields = split(line);
  if (fields.size() != expected)
    fail(path, fmt::format("line {}: {} fields, the header has {}", lineno, fields.size(), expected));
  std::vector<double> row(expected);
  for (std::size_t i = 0; i < expected; ++i)
    if (!parse_number(fields[i], row[i]))
      fail(path, fmt::format("line {}: field {} ('{}') is not a number", lineno, i + 1, fields[i]));
  return row;
}

struct Lines {
  std::vector<std::string> lines;
  bool last_complete = true;  ///< false if the file does not end with a newline (a torn last write)
};

Lines read_lines(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail(path, "file does not exist");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, fmt::format("cannot open: {}", std::strerror(errno)));
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  Lines out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) out.lines.push_back(line);
  out.last_complete = text.empty() || text.back() == '\n';
  return out;
}

std::vector<std::string> header_names(std::string_view line) {
  std::vector<std::string> names;
  for (const auto f : split(line)) names.emplace_back(f);
  return names;
}

}  // namespace

CsvSeries::CsvSeries(fs::path path, std::vector<std::string> columns, const std::vector<std::string>& comments)
    : path_(std::move(path)), columns_(std::move(columns)) {
  check_columns(columns_, path_);
  std::string text;
  for (const auto& c : comments) {
    if (c.find_first_of("\n\r") != std::string::npos) fail(path_, "a comment must be a single line");
    text += "# " + c + "\n";
  }
  text += join(columns_) + "\n";
  file_.reset(std::fopen(path_.c_str(), "wb"));
  if (!file_) fail(path_, fmt::format("cannot create: {}", std::strerror(errno)));
  if (std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size() || std::fflush(file_.get()) != 0)
    fail(path_, fmt::format("cannot write: {}", std::strerror(errno)));
}

CsvSeries::CsvSeries(Reopen, fs::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  file_.reset(std::fopen(path_.c_str(), "ab"));
  if (!file_) fail(path_, fmt::format("cannot open for appending: {}", std::strerror(errno)));
}

CsvSeries CsvSeries::reopen(fs::path path, std::vector<std::string> columns, double restart_time) {
  check_columns(columns, path);
  Lines in = read_lines(path);
  if (!in.last_complete) in.lines.pop_back();  // a row cut short by a crash
  std::string kept;
  bool have_header = false;
  for (std::size_t i = 0; i < in.lines.size(); ++i) {
    const std::string& line = in.lines[i];
    if (!is_skipped(line)) {
      if (!have_header) {
        if (header_names(line) != columns)
          fail(path, fmt::format("header '{}' differs from the columns of the series '{}'", trim(line), join(columns)));
        have_header = true;
      } else if (parse_row(line, columns.size(), path, i + 1).front() > restart_time) {
        break;  // the run is restarted before this row: drop it and everything after it
      }
    }
    kept += line + "\n";
  }
  if (!have_header) fail(path, "has no header line");
  detail::write_text_atomically(path, kept, "csv");
  return CsvSeries(Reopen{}, std::move(path), std::move(columns));
}

void CsvSeries::append(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    fail(path_,
         fmt::format("row has {} values, the series has {} columns ({})", row.size(), columns_.size(), join(columns_)));
  if (!file_) fail(path_, "series is closed (moved from)");
  std::string line;
  std::array<char, 32> buf{};
  for (std::size_t i = 0; i < row.size(); ++i) {
    // Same text as printf("%.17g"), independent of the C locale.
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), row[i], std::chars_format::general, 17);
    if (ec != std::errc()) fail(path_, "cannot format a number");
    if (i > 0) line += ',';
    line.append(buf.data(), end);
  }
  line += '\n';
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() || std::fflush(file_.get()) != 0)
    fail(path_, fmt::format("cannot write: {}", std::strerror(errno)));
}

const std::vector<double>& CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  throw IoError(fmt::format("csv table has no column '{}' (columns: {})", name, all));
}

CsvTable read_csv(const fs::path& path) {
  const Lines in = read_lines(path);
  CsvTable t;
  bool have_header = false;
  for (std::size_t i = 0; i < in.lines.size(); ++i) {
    const std::string& line = in.lines[i];
    if (is_skipped(line)) continue;
    if (!have_header) {
      t.names = header_names(line);
      t.columns.resize(t.names.size());
      have_header = true;
      continue;
    }
    const auto row = parse_row(line, t.names.size(), path, i + 1);
    for (std::size_t c = 0; c < row.size(); ++c) t.columns[c].push_back(row[c]);
  }
  if (!have_header) fail(path, "has no header line");
  return t;
}

}  // namespace sph::io
