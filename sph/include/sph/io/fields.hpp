#pragma once
/// Named particle fields as the output layer sees them: flat, typed views of contiguous memory.
///
/// Writers take views (`FieldView`, grouped into one `ParticleBlock` per particle set), so they do
/// not depend on how a `ParticleSet` stores its fields. Readers return owned copies (`FieldData`,
/// `BlockData`); `restore` copies them back into storage through mutable views (`MutableFieldView`).
///
/// A field holds `count` particles (rows) of `components` values each: 1 for a scalar, Dim for a
/// vector, 9 for a 3x3 tensor stored row-major (xx xy xz yx yy yz zx zy zz, the order ParaView
/// expects). Eigen matrices are column-major by default; their views set `column_major`, and the
/// writers transpose each k x k block on the way out and `restore` transposes it back (a permutation,
/// so a round trip is bit-exact). Values are float64 or int32 (set ids, flags).
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sph::io {

/// Error of the output layer; the message names the file and, where there is one, the dataset.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FieldType { Float64, Int32 };

inline const char* type_name(FieldType t) { return t == FieldType::Float64 ? "float64" : "int32"; }

/// Read-only view of one field: `count * components` values of `type` starting at `data`.
struct FieldView {
  std::string name;
  FieldType type = FieldType::Float64;
  const void* data = nullptr;
  std::size_t count = 0;      ///< number of particles (rows)
  int components = 1;         ///< values per particle
  bool column_major = false;  ///< square matrices stored column-major in memory (Eigen default)

  std::size_t size() const { return count * static_cast<std::size_t>(components); }
};

/// Writable view of one field, for restoring data that a reader returned.
struct MutableFieldView {
  std::string name;
  FieldType type = FieldType::Float64;
  void* data = nullptr;
  std::size_t count = 0;
  int components = 1;
  bool column_major = false;

  std::size_t size() const { return count * static_cast<std::size_t>(components); }
};

/// The fields of one particle set, all with the same count.
struct ParticleBlock {
  std::string name;  ///< particle set name
  std::vector<FieldView> fields;
};

struct MutableParticleBlock {
  std::string name;
  std::vector<MutableFieldView> fields;
};

/// An owned field, values row-major, as a reader returns it. Only the vector of `type` is used.
struct FieldData {
  std::string name;
  FieldType type = FieldType::Float64;
  std::size_t count = 0;
  int components = 1;
  std::vector<double> f64;
  std::vector<std::int32_t> i32;
};

/// An owned particle set.
struct BlockData {
  std::string name;
  std::size_t count = 0;
  std::vector<FieldData> fields;

  const FieldData* find(std::string_view field) const {
    for (const auto& f : fields)
      if (f.name == field) return &f;
    return nullptr;
  }
  const FieldData& field(std::string_view field_name) const {
    if (const auto* f = find(field_name)) return *f;
    throw IoError("particle set '" + name + "' has no field '" + std::string(field_name) + "'");
  }
};

// ---- views of std::vector storage -----------------------------------------------------------------

inline FieldView view(std::string name, const std::vector<double>& v) {
  return {std::move(name), FieldType::Float64, v.data(), v.size(), 1, false};
}
inline FieldView view(std::string name, const std::vector<std::int32_t>& v) {
  return {std::move(name), FieldType::Int32, v.data(), v.size(), 1, false};
}
inline MutableFieldView mutable_view(std::string name, std::vector<double>& v) {
  return {std::move(name), FieldType::Float64, v.data(), v.size(), 1, false};
}
inline MutableFieldView mutable_view(std::string name, std::vector<std::int32_t>& v) {
  return {std::move(name), FieldType::Int32, v.data(), v.size(), 1, false};
}

namespace detail {
template <int Rows, int Cols, int Options>
constexpr void check_matrix_layout() {
  static_assert(Rows > 0 && Cols > 0, "only fixed-size Eigen types can be viewed");
  static_assert(Cols == 1 || Rows == Cols, "only vectors and square matrices can be viewed");
  static_assert(sizeof(Eigen::Matrix<double, Rows, Cols, Options>) == sizeof(double) * Rows * Cols,
                "an Eigen fixed-size matrix must be tightly packed to be viewed as contiguous doubles");
}
template <int Rows, int Cols, int Options>
constexpr bool is_column_major() {
  return Cols > 1 && (Options & Eigen::RowMajor) == 0;
}
}  // namespace detail

/// View of a vector of fixed-size Eigen vectors (components = Rows) or square matrices (Rows*Rows).
template <int Rows, int Cols, int Options, int MaxRows, int MaxCols>
FieldView view(std::string name, const std::vector<Eigen::Matrix<double, Rows, Cols, Options, MaxRows, MaxCols>>& v) {
  detail::check_matrix_layout<Rows, Cols, Options>();
  return {std::move(name), FieldType::Float64, v.empty() ? nullptr : v.front().data(),
          v.size(),        Rows * Cols,        detail::is_column_major<Rows, Cols, Options>()};
}

template <int Rows, int Cols, int Options, int MaxRows, int MaxCols>
MutableFieldView mutable_view(std::string name,
                              std::vector<Eigen::Matrix<double, Rows, Cols, Options, MaxRows, MaxCols>>& v) {
  detail::check_matrix_layout<Rows, Cols, Options>();
  return {std::move(name), FieldType::Float64, v.empty() ? nullptr : v.front().data(),
          v.size(),        Rows * Cols,        detail::is_column_major<Rows, Cols, Options>()};
}

/// Read-only views of writable ones: list a set's fields once (mutable) for both writing and restoring.
inline FieldView as_const(const MutableFieldView& f) {
  return {f.name, f.type, f.data, f.count, f.components, f.column_major};
}
inline ParticleBlock as_const(const MutableParticleBlock& b) {
  ParticleBlock v{b.name, {}};
  for (const auto& f : b.fields) v.fields.push_back(as_const(f));
  return v;
}

// ---- layout conversion ----------------------------------------------------------------------------

/// Side k of a column-major field's k x k blocks; throws if `components` is not a square.
inline int matrix_side(const std::string& field, int components) {
  const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(components))));
  if (k * k != components)
    throw IoError("field '" + field + "' is marked column-major but has " + std::to_string(components) +
                  " components, not a square number");
  return k;
}

/// Copy `count` k x k blocks from `src` to `dst`, transposing each block (row <-> column major).
inline void transpose_blocks(const double* src, double* dst, std::size_t count, int k) {
  const auto kk = static_cast<std::size_t>(k) * static_cast<std::size_t>(k);
  for (std::size_t p = 0; p < count; ++p)
    for (int r = 0; r < k; ++r)
      for (int c = 0; c < k; ++c)
        dst[p * kk + static_cast<std::size_t>(c * k + r)] = src[p * kk + static_cast<std::size_t>(r * k + c)];
}

/// Owned, row-major copy of a view.
inline FieldData copy_field(const FieldView& f) {
  FieldData d{f.name, f.type, f.count, f.components, {}, {}};
  if (f.size() > 0 && f.data == nullptr) throw IoError("field '" + f.name + "' has no data");
  if (f.type == FieldType::Int32) {
    const auto* p = static_cast<const std::int32_t*>(f.data);
    d.i32.assign(p, p + f.size());
    return d;
  }
  const auto* p = static_cast<const double*>(f.data);
  d.f64.resize(f.size());
  if (f.column_major)
    transpose_blocks(p, d.f64.data(), f.count, matrix_side(f.name, f.components));
  else if (f.size() > 0)
    std::memcpy(d.f64.data(), p, f.size() * sizeof(double));
  return d;
}

/// Owned copy of a block (for a `Checkpoint`); the count is that of the first field.
inline BlockData copy_block(const ParticleBlock& b) {
  BlockData d{b.name, b.fields.empty() ? 0 : b.fields.front().count, {}};
  for (const auto& f : b.fields) d.fields.push_back(copy_field(f));
  return d;
}

/// View of an owned field; throws if its values do not number count * components.
inline FieldView view(const FieldData& f) {
  const bool f64 = f.type == FieldType::Float64;
  const std::size_t n = f64 ? f.f64.size() : f.i32.size();
  if (n != f.count * static_cast<std::size_t>(f.components))
    throw IoError("field '" + f.name + "' holds " + std::to_string(n) + " values, not count * components = " +
                  std::to_string(f.count) + " * " + std::to_string(f.components));
  const void* p = f64 ? static_cast<const void*>(f.f64.data()) : f.i32.data();
  return {f.name, f.type, p, f.count, f.components, false};
}

inline ParticleBlock view(const BlockData& b) {
  ParticleBlock v{b.name, {}};
  for (const auto& f : b.fields) v.fields.push_back(view(f));
  return v;
}

/// Copy `src` into `dst`: same type, count and components, else IoError naming `where` and the field.
inline void copy_into(const FieldData& src, const MutableFieldView& dst, const std::string& where) {
  const std::string what = where + " field '" + dst.name + "'";
  if (src.type != dst.type)
    throw IoError(what + ": stored as " + type_name(src.type) + ", destination is " + type_name(dst.type));
  if (src.count != dst.count || src.components != dst.components)
    throw IoError(what + ": stored shape [" + std::to_string(src.count) + ", " + std::to_string(src.components) +
                  "], destination shape [" + std::to_string(dst.count) + ", " + std::to_string(dst.components) + "]");
  if ((src.type == FieldType::Float64 ? src.f64.size() : src.i32.size()) != dst.size())
    throw IoError(what + ": stored field does not hold count * components values");
  if (dst.size() == 0) return;
  if (dst.data == nullptr) throw IoError(what + ": destination has no data");
  if (src.type == FieldType::Int32) {
    std::memcpy(dst.data, src.i32.data(), src.i32.size() * sizeof(std::int32_t));
  } else if (dst.column_major) {
    transpose_blocks(src.f64.data(), static_cast<double*>(dst.data), dst.count, matrix_side(dst.name, dst.components));
  } else {
    std::memcpy(dst.data, src.f64.data(), src.f64.size() * sizeof(double));
  }
}

/// Copy every field of `dst` from the block of the same name in `blocks`. Resize the storage to the
/// stored count first (`BlockData::count`); a missing set or field or a shape mismatch throws.
inline void restore(const std::vector<BlockData>& blocks, const MutableParticleBlock& dst) {
  for (const auto& b : blocks) {
    if (b.name != dst.name) continue;
    for (const auto& f : dst.fields) {
      const FieldData* src = b.find(f.name);
      if (src == nullptr) throw IoError("particle set '" + b.name + "' has no stored field '" + f.name + "'");
      copy_into(*src, f, "particle set '" + b.name + "'");
    }
    return;
  }
  throw IoError("no stored particle set '" + dst.name + "'");
}

}  // namespace sph::io
