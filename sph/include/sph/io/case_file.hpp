#pragma once
/// Reading case files (TOML). Every parameter of a case comes from its file.
///
/// `Config` is a view of one table of a parsed file. Every read is checked: a missing key, a value of the
/// wrong type or a value out of range throws `CaseFileError` with the file, the dotted key and the value.
/// Keys that are never read are errors too: call `check_all_used()` after reading a file, and a
/// misspelt key (`youngs_modulus` for `E`) is reported instead of silently ignored.
/// Only this header's implementation includes toml++ (I/O at the edge).
#include <sph/core/types.hpp>

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sph::io {

class CaseFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Admissible interval for a number; open or closed at each end.
struct Bounds {
  Real lo = -std::numeric_limits<Real>::infinity();
  Real hi = std::numeric_limits<Real>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Bounds any() { return {}; }
  static Bounds positive() { return {0.0, std::numeric_limits<Real>::infinity(), true, false}; }
  static Bounds non_negative() { return {0.0, std::numeric_limits<Real>::infinity(), false, false}; }
  static Bounds closed(Real a, Real b) { return {a, b, false, false}; }
  static Bounds half_open(Real a, Real b) { return {a, b, false, true}; }  ///< [a, b)
  static Bounds open(Real a, Real b) { return {a, b, true, true}; }

  bool contains(Real x) const;
  std::string describe() const;  ///< e.g. "in (0, inf)"
};

class Config {
 public:
  /// Parse a file; syntax errors name the file, line and column.
  static Config load(const std::filesystem::path& file);
  /// Parse TOML text; `source_name` stands for the file name in messages.
  static Config parse(std::string_view text, std::string source_name);

  const std::string& source() const;
  /// Dotted path of this table within the file ("" for the root).
  const std::string& path() const { return prefix_; }
  /// "file: key 'a.b'" — used to build messages that name the key.
  std::string where(std::string_view key) const;

  bool has(std::string_view key) const;

  Real real(std::string_view key, Bounds b = Bounds::any()) const;
  Real real_or(std::string_view key, Real fallback, Bounds b = Bounds::any()) const;
  std::int64_t integer(std::string_view key, std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
  std::int64_t integer_or(std::string_view key, std::int64_t fallback,
                          std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                          std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
  bool boolean(std::string_view key) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string fallback) const;
  /// A string that must be one of `choices`; otherwise the error lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& choices) const;
  std::string choice_or(std::string_view key, const std::vector<std::string>& choices, std::string fallback) const;
  std::vector<Real> reals(std::string_view key, Bounds b = Bounds::any()) const;
  std::vector<std::string> strings(std::string_view key) const;
  std::vector<bool> booleans(std::string_view key) const;

  /// A sub-table; missing is an error.
  Config table(std::string_view key) const;
  /// An array of tables ([[key]]); missing gives an empty vector.
  std::vector<Config> tables(std::string_view key) const;

  /// Throws naming every key of this table (recursively) that no read has touched.
  void check_all_used() const;
  /// Mark every key of this table (recursively) as read: for parts of a file validated elsewhere.
  void mark_all_used() const;

  /// Throw a CaseFileError about `key` with `message` (for checks that involve several keys).
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  struct Impl;

 private:
  Config(std::shared_ptr<Impl> impl, const void* table, std::string prefix)
      : impl_(std::move(impl)), table_(table), prefix_(std::move(prefix)) {}
  std::string full_key(std::string_view key) const;
  const void* node(std::string_view key) const;  ///< toml::node*, marks the key as used

  std::shared_ptr<Impl> impl_;
  const void* table_;  ///< toml::table*
  std::string prefix_;
};

}  // namespace sph::io
