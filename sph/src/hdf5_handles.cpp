#include "hdf5_handles.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace sph::io::detail {

namespace {

herr_t innermost_message(unsigned /*n*/, const H5E_error2_t* err, void* out) {
  auto* s = static_cast<std::string*>(out);
  try {
    if (err != nullptr && err->desc != nullptr && err->desc[0] != '\0')
      *s = fmt::format("{} (in {})", err->desc, err->func_name != nullptr ? err->func_name : "?");
  } catch (...) {
    return -1;
  }
  return 0;
}

herr_t collect_attribute(hid_t /*loc*/, const char* name, const H5A_info_t* /*info*/, void* out) {
  try {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  } catch (...) {
    return -1;
  }
  return 0;
}

/// A fixed-length, null-padded string type of `size` bytes (at least 1: HDF5 has no empty strings).
Hid string_type(std::size_t size, const Ctx& ctx, std::string_view object) {
  Hid t = checked(H5Tcopy(H5T_C_S1), &H5Tclose, ctx, object, "cannot create a string type");
  checked(H5Tset_size(t, std::max<std::size_t>(size, 1)), ctx, object, "cannot size a string type");
  checked(H5Tset_strpad(t, H5T_STR_NULLPAD), ctx, object, "cannot create a string type");
  return t;
}

/// Check that `type` (of `what` at `object`) is a fixed-length string and return its size.
std::size_t fixed_string_size(hid_t type, const Ctx& ctx, std::string_view object, std::string_view what) {
  if (H5Tget_class(type) != H5T_STRING) ctx.fail(object, fmt::format("{} is not a string", what));
  if (H5Tis_variable_str(type) > 0) ctx.fail(object, fmt::format("{} is a variable-length string", what));
  const std::size_t size = H5Tget_size(type);
  if (size == 0) ctx.fail_hdf5(object, fmt::format("cannot get the size of {}", what));
  return size;
}

std::string strip_padding(std::vector<char> buf) {
  std::string s(buf.begin(), buf.end());
  const auto end = s.find_last_not_of('\0');
  s.erase(end == std::string::npos ? 0 : end + 1);
  return s;
}

std::string child(std::string_view object, std::string_view name) {
  return fmt::format("{}/{}", object == "/" ? "" : object, name);
}

Hid open_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object) {
  const htri_t exists = H5Aexists(obj, name);
  if (exists < 0) ctx.fail_hdf5(object, fmt::format("cannot look up attribute '{}'", name));
  if (exists == 0) ctx.fail(object, fmt::format("attribute '{}' is missing", name));
  return checked(H5Aopen(obj, name, H5P_DEFAULT), &H5Aclose, ctx, object,
                 fmt::format("cannot open attribute '{}'", name));
}

template <class T>
void write_scalar_attr(hid_t obj, const char* name, const T& value, hid_t file_type, hid_t mem_type, const Ctx& ctx,
                       std::string_view object) {
  const std::string what = fmt::format("cannot write attribute '{}'", name);
  Hid space = checked(H5Screate(H5S_SCALAR), &H5Sclose, ctx, object, what);
  Hid attr = checked(H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), &H5Aclose, ctx, object, what);
  checked(H5Awrite(attr, mem_type, &value), ctx, object, what);
  attr.close(ctx, object);
}

template <class T>
T read_scalar_attr(hid_t obj, const char* name, H5T_class_t expected, hid_t mem_type, const Ctx& ctx,
                   std::string_view object) {
  Hid attr = open_attr(obj, name, ctx, object);
  Hid type = checked(H5Aget_type(attr), &H5Tclose, ctx, object, "cannot get an attribute type");
  Hid space = checked(H5Aget_space(attr), &H5Sclose, ctx, object, "cannot get an attribute shape");
  if (H5Tget_class(type) != expected || H5Sget_simple_extent_npoints(space) != 1)
    ctx.fail(object, fmt::format("attribute '{}' is not a single {}", name,
                                 expected == H5T_FLOAT ? "floating-point number" : "integer"));
  T value{};
  checked(H5Aread(attr, mem_type, &value), ctx, object, fmt::format("cannot read attribute '{}'", name));
  return value;
}

}  // namespace

void Ctx::fail(std::string_view object, std::string_view message) const {
  if (object.empty()) throw IoError(fmt::format("{} '{}': {}", kind, file.string(), message));
  throw IoError(fmt::format("{} '{}', at '{}': {}", kind, file.string(), object, message));
}

void Ctx::fail_hdf5(std::string_view object, std::string_view action) const {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, &innermost_message, &detail);
  H5Eclear2(H5E_DEFAULT);
  const std::string where = object.empty() ? std::string() : fmt::format(", at '{}'", object);
  throw IoError(fmt::format("{} '{}'{}: {}{}", kind, file.string(), where, action,
                            detail.empty() ? std::string() : ": HDF5: " + detail));
}

void write_attr(hid_t obj, const char* name, double value, const Ctx& ctx, std::string_view object) {
  write_scalar_attr(obj, name, value, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, ctx, object);
}

void write_attr(hid_t obj, const char* name, std::int64_t value, const Ctx& ctx, std::string_view object) {
  write_scalar_attr(obj, name, value, H5T_STD_I64LE, H5T_NATIVE_INT64, ctx, object);
}

void write_attr(hid_t obj, const char* name, const std::string& value, const Ctx& ctx, std::string_view object) {
  const std::string what = fmt::format("cannot write attribute '{}'", name);
  Hid type = string_type(value.size(), ctx, object);
  Hid space = checked(H5Screate(H5S_SCALAR), &H5Sclose, ctx, object, what);
  Hid attr = checked(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), &H5Aclose, ctx, object, what);
  std::vector<char> buf(std::max<std::size_t>(value.size(), 1), '\0');
  std::copy(value.begin(), value.end(), buf.begin());
  checked(H5Awrite(attr, type, buf.data()), ctx, object, what);
  attr.close(ctx, object);
}

double read_f64_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object) {
  return read_scalar_attr<double>(obj, name, H5T_FLOAT, H5T_NATIVE_DOUBLE, ctx, object);
}

std::int64_t read_i64_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object) {
  return read_scalar_attr<std::int64_t>(obj, name, H5T_INTEGER, H5T_NATIVE_INT64, ctx, object);
}

std::string read_string_attr(hid_t obj, const char* name, const Ctx& ctx, std::string_view object) {
  Hid attr = open_attr(obj, name, ctx, object);
  Hid type = checked(H5Aget_type(attr), &H5Tclose, ctx, object, "cannot get an attribute type");
  const std::string what = fmt::format("attribute '{}'", name);
  std::vector<char> buf(fixed_string_size(type, ctx, object, what));
  checked(H5Aread(attr, type, buf.data()), ctx, object, "cannot read " + what);
  return strip_padding(std::move(buf));
}

std::vector<std::string> attribute_names(hid_t obj, const Ctx& ctx, std::string_view object) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  checked(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, &collect_attribute, &names), ctx, object,
          "cannot list attributes");
  return names;
}

void write_string_dataset(hid_t group, const std::string& name, const std::string& value, const Ctx& ctx,
                          std::string_view object) {
  const std::string path = child(object, name);
  Hid type = string_type(value.size(), ctx, path);
  Hid space = checked(H5Screate(H5S_SCALAR), &H5Sclose, ctx, path, "cannot create a dataspace");
  Hid dset = checked(H5Dcreate2(group, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), &H5Dclose,
                     ctx, path, "cannot create dataset");
  std::vector<char> buf(std::max<std::size_t>(value.size(), 1), '\0');
  std::copy(value.begin(), value.end(), buf.begin());
  checked(H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), ctx, path, "cannot write dataset");
  dset.close(ctx, path);
}

std::string read_string_dataset(hid_t group, const std::string& name, const Ctx& ctx, std::string_view object) {
  const std::string path = child(object, name);
  Hid dset = checked(H5Dopen2(group, name.c_str(), H5P_DEFAULT), &H5Dclose, ctx, path, "cannot open dataset");
  Hid type = checked(H5Dget_type(dset), &H5Tclose, ctx, path, "cannot get the dataset type");
  Hid space = checked(H5Dget_space(dset), &H5Sclose, ctx, path, "cannot get the dataset shape");
  if (H5Sget_simple_extent_npoints(space) != 1) ctx.fail(path, "is not a single string");
  std::vector<char> buf(fixed_string_size(type, ctx, path, "dataset"));
  checked(H5Dread(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), ctx, path, "cannot read dataset");
  return strip_padding(std::move(buf));
}

std::vector<std::string> link_names(hid_t group, const Ctx& ctx, std::string_view object) {
  H5G_info_t info{};
  checked(H5Gget_info(group, &info), ctx, object, "cannot list the group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) ctx.fail_hdf5(object, "cannot list the group");
    std::vector<char> buf(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, buf.data(), buf.size(), H5P_DEFAULT) < 0)
      ctx.fail_hdf5(object, "cannot list the group");
    names.emplace_back(buf.data(), static_cast<std::size_t>(len));
  }
  return names;
}

Hid create_group(hid_t parent, const std::string& name, const Ctx& ctx, std::string_view object) {
  return checked(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), &H5Gclose, ctx, object,
                 "cannot create group");
}

Hid open_group(hid_t parent, const std::string& name, const Ctx& ctx, std::string_view object) {
  const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  if (exists < 0) ctx.fail_hdf5(object, "cannot look up group");
  if (exists == 0) ctx.fail(object, "group is missing");
  return checked(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), &H5Gclose, ctx, object, "cannot open group");
}

}  // namespace sph::io::detail
