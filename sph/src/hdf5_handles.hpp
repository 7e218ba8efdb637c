#pragma once
/// Internal to sph/io: RAII handles over the HDF5 C API, errors as IoError naming file and object.
#include <sph/io/fields.hpp>

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sph::io::detail {

/// Turns HDF5's automatic error printing off while alive and restores the previous handler after.
class QuietHdf5 {
 public:
  QuietHdf5() {
    if (H5Eget_auto2(H5E_DEFAULT, &func_, &data_) < 0) {
      func_ = nullptr;
      data_ = nullptr;
    }
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// The file being read or written, to build messages: "checkpoint 'a.h5': dataset '/x': ...".
struct Ctx {
  std::string kind;  ///< "snapshot" or "checkpoint"
  std::filesystem::path file;

  [[noreturn]] void fail(std::string_view object, std::string_view message) const;
  /// As fail(), with the innermost message from HDF5's error stack appended (and the stack cleared).
  [[noreturn]] void fail_hdf5(std::string_view object, std::string_view action) const;
};

/// An owned HDF5 identifier with the function that closes it.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }

  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: pass straight to the C API

  /// Close now and check the result (a file's data are flushed on close).
  void close(const Ctx& ctx, std::string_view object) {
    const herr_t rc = closer_ != nullptr && id_ >= 0 ? closer_(id_) : 0;
    id_ = H5I_INVALID_HID;
    if (rc < 0) ctx.fail_hdf5(object, "cannot close");
  }

 private:
  void reset() noexcept {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Wrap `id` or throw "action" if it is negative.
inline Hid checked(hid_t id, Hid::Closer closer, const Ctx& ctx, std::string_view object, std::string_view action) {
  if (id < 0) ctx.fail_hdf5(object, action);
  return Hid(id, closer);
}
inline void checked(herr_t rc, const Ctx& ctx, std::string_view object, std::string_view action) {
  if (rc < 0) ctx.fail_hdf5(object, action);
}

// Attributes (scalars on a group or file) and string datasets.
void write_attr(hid_t obj, const char* name, double value, const Ctx& ctx, std::string_view object);
void write_attr(hid_t obj, const char* name, std::int64_t value, const Ctx& ctx, std::string_view object);
void write_attr(hid_t obj, const char* name, const std::string& value, const Ctx& ctx, std::string_view object);
double read_f64_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object);
std::int64_t read_i64_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object);
std::string read_string_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object);
std::vector<std::string> attribute_names(hid_t obj, const Ctx& ctx, std::string_view object);

void write_string_dataset(hid_t group, const std::string& name, const std::string& value, const Ctx& ctx,
                          std::string_view object);
std::string read_string_dataset(hid_t group, const std::string& name, const Ctx& ctx, std::string_view object);
std::vector<std::string> link_names(hid_t group, const Ctx& ctx, std::string_view object);

Hid create_group(hid_t parent, const std::string& name, const Ctx& ctx, std::string_view object);
/// Open a group that must exist ("group is missing" otherwise).
Hid open_group(hid_t parent, const std::string& name, const Ctx& ctx, std::string_view object);

}  // namespace sph::io::detail
