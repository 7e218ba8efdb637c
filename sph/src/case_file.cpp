#include <sph/io/case_file.hpp>

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

namespace sph::io {

struct Config::Impl {
  std::string source;
  toml::table root;
  mutable std::mutex mutex;
  mutable std::set<std::string> used;  ///< full dotted keys read so far
};

namespace {

std::string show(const toml::node& n) {
  std::ostringstream os;
  if (n.is_table()) return "a table";
  if (n.is_array()) {
    os << toml::toml_formatter{*n.as_array()};
    return os.str();
  }
  n.visit([&](auto&& v) {
    if constexpr (toml::is_string<decltype(v)>) os << '"' << v.get() << '"';
    // fmt: shortest round-trip digits (an ostream would print 0.5000001 as 0.5) and true/false, not 1/0.
    else if constexpr (toml::is_number<decltype(v)> || toml::is_boolean<decltype(v)>) os << fmt::format("{}", v.get());
    else if constexpr (toml::is_value<decltype(v)>) os << v.get();
    else os << "?";
  });
  return os.str();
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    default: return "date/time";
  }
}

std::string fmt_real(Real x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{}", x);
}

}  // namespace

bool Bounds::contains(Real x) const {
  if (!std::isfinite(x)) return false;
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

std::string Bounds::describe() const {
  // An infinite end is never in the interval (contains() rejects non-finite values): show it open.
  return fmt::format("in {}{}, {}{}", lo_open || std::isinf(lo) ? '(' : '[', fmt_real(lo), fmt_real(hi),
                     hi_open || std::isinf(hi) ? ')' : ']');
}

Config Config::load(const std::filesystem::path& file) {
  auto impl = std::make_shared<Impl>();
  impl->source = file.string();
  if (!std::filesystem::exists(file)) throw CaseFileError(fmt::format("{}: case file not found", impl->source));
  try {
    impl->root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw CaseFileError(fmt::format("{}:{}:{}: TOML syntax error: {}", impl->source, b.line, b.column, e.description()));
  }
  const void* root = &impl->root;
  return Config(std::move(impl), root, "");
}

Config Config::parse(std::string_view text, std::string source_name) {
  auto impl = std::make_shared<Impl>();
  impl->source = std::move(source_name);
  try {
    impl->root = toml::parse(text, impl->source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw CaseFileError(fmt::format("{}:{}:{}: TOML syntax error: {}", impl->source, b.line, b.column, e.description()));
  }
  const void* root = &impl->root;
  return Config(std::move(impl), root, "");
}

const std::string& Config::source() const { return impl_->source; }

std::string Config::full_key(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

std::string Config::where(std::string_view key) const { return fmt::format("{}: key '{}'", source(), full_key(key)); }

void Config::fail(std::string_view key, std::string_view message) const {
  throw CaseFileError(fmt::format("{}: {}", where(key), message));
}

bool Config::has(std::string_view key) const {
  return static_cast<const toml::table*>(table_)->get(key) != nullptr;
}

const void* Config::node(std::string_view key) const {
  const toml::node* n = static_cast<const toml::table*>(table_)->get(key);
  if (!n) fail(key, "is missing");
  std::lock_guard lock(impl_->mutex);
  impl_->used.insert(full_key(key));
  return n;
}

Real Config::real(std::string_view key, Bounds b) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  Real x;
  if (n.is_floating_point()) x = n.as_floating_point()->get();
  else if (n.is_integer()) x = static_cast<Real>(n.as_integer()->get());
  else fail(key, fmt::format("must be a number, got {} {}", type_name(n), show(n)));
  if (!b.contains(x)) fail(key, fmt::format("= {} is out of range: must be {}", show(n), b.describe()));
  return x;
}

Real Config::real_or(std::string_view key, Real fallback, Bounds b) const {
  return has(key) ? real(key, b) : fallback;
}

std::int64_t Config::integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_integer()) fail(key, fmt::format("must be an integer, got {} {}", type_name(n), show(n)));
  const auto x = n.as_integer()->get();
  if (x < lo || x > hi) fail(key, fmt::format("= {} is out of range: must be in [{}, {}]", x, lo, hi));
  return x;
}

std::int64_t Config::integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool Config::boolean(std::string_view key) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_boolean()) fail(key, fmt::format("must be true or false, got {} {}", type_name(n), show(n)));
  return n.as_boolean()->get();
}

bool Config::boolean_or(std::string_view key, bool fallback) const { return has(key) ? boolean(key) : fallback; }

std::string Config::string(std::string_view key) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_string()) fail(key, fmt::format("must be a string, got {} {}", type_name(n), show(n)));
  return n.as_string()->get();
}

std::string Config::string_or(std::string_view key, std::string fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string Config::choice(std::string_view key, const std::vector<std::string>& choices) const {
  auto s = string(key);
  for (const auto& c : choices)
    if (c == s) return s;
  fail(key, fmt::format("= \"{}\" is not one of: {}", s, fmt::join(choices, ", ")));
}

std::string Config::choice_or(std::string_view key, const std::vector<std::string>& choices,
                              std::string fallback) const {
  return has(key) ? choice(key, choices) : fallback;
}

std::vector<Real> Config::reals(std::string_view key, Bounds b) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_array()) fail(key, fmt::format("must be an array of numbers, got {} {}", type_name(n), show(n)));
  std::vector<Real> out;
  for (const auto& e : *n.as_array()) {
    Real x;
    if (e.is_floating_point()) x = e.as_floating_point()->get();
    else if (e.is_integer()) x = static_cast<Real>(e.as_integer()->get());
    else fail(key, fmt::format("must be an array of numbers, element {} is {}", show(e), type_name(e)));
    if (!b.contains(x))
      fail(key, fmt::format("element {} of {} is out of range: must be {}", show(e), show(n), b.describe()));
    out.push_back(x);
  }
  return out;
}

std::vector<std::string> Config::strings(std::string_view key) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_array()) fail(key, fmt::format("must be an array of strings, got {} {}", type_name(n), show(n)));
  std::vector<std::string> out;
  for (const auto& e : *n.as_array()) {
    if (!e.is_string()) fail(key, fmt::format("must be an array of strings, element {} is {}", show(e), type_name(e)));
    out.push_back(e.as_string()->get());
  }
  return out;
}

std::vector<bool> Config::booleans(std::string_view key) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_array()) fail(key, fmt::format("must be an array of booleans, got {} {}", type_name(n), show(n)));
  std::vector<bool> out;
  for (const auto& e : *n.as_array()) {
    if (!e.is_boolean()) fail(key, fmt::format("must be an array of booleans, element {} is {}", show(e), type_name(e)));
    out.push_back(e.as_boolean()->get());
  }
  return out;
}

Config Config::table(std::string_view key) const {
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_table()) fail(key, fmt::format("must be a table, got {} {}", type_name(n), show(n)));
  return Config(impl_, n.as_table(), full_key(key));
}

std::vector<Config> Config::tables(std::string_view key) const {
  std::vector<Config> out;
  if (!has(key)) return out;
  const auto& n = *static_cast<const toml::node*>(node(key));
  if (!n.is_array_of_tables()) fail(key, fmt::format("must be an array of tables ([[{}]]), got {}", key, type_name(n)));
  std::size_t k = 0;
  for (const auto& e : *n.as_array())
    out.push_back(Config(impl_, e.as_table(), fmt::format("{}[{}]", full_key(key), k++)));
  return out;
}

namespace {
template <class Visit>
void walk_keys(const toml::table& t, const std::string& prefix, Visit&& visit) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (!visit(key)) continue;
    if (v.is_table()) walk_keys(*v.as_table(), key, visit);
    if (v.is_array_of_tables()) {
      std::size_t i = 0;
      for (const auto& e : *v.as_array()) walk_keys(*e.as_table(), fmt::format("{}[{}]", key, i++), visit);
    }
  }
}
}  // namespace

void Config::mark_all_used() const {
  std::lock_guard lock(impl_->mutex);
  walk_keys(*static_cast<const toml::table*>(table_), prefix_, [&](const std::string& key) {
    impl_->used.insert(key);
    return true;
  });
}

void Config::check_all_used() const {
  std::vector<std::string> unknown;
  std::lock_guard lock(impl_->mutex);
  walk_keys(*static_cast<const toml::table*>(table_), prefix_, [&](const std::string& key) {
    if (impl_->used.count(key)) return true;
    unknown.push_back(key);
    return false;
  });
  if (!unknown.empty())
    throw CaseFileError(fmt::format("{}: unknown key{} {} (misspelt, or not used by this case)", source(),
                                    unknown.size() > 1 ? "s" : "", fmt::join(unknown, ", ")));
}

}  // namespace sph::io
