#include <sph/io/hdf5_io.hpp>

#include "atomic_file.hpp"
#include "hdf5_handles.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <sstream>

namespace sph::io {

namespace fs = std::filesystem;
using detail::checked;
using detail::Ctx;
using detail::Hid;

namespace {

constexpr const char* snapshot_format = "sph-geo snapshot";
constexpr const char* checkpoint_format = "sph-geo checkpoint";
constexpr std::int64_t format_version = 1;

std::string join_path(std::string_view parent, std::string_view name) {
  return fmt::format("{}/{}", parent == "/" ? "" : parent, name);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : "\n") + n;
  return s;
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> names;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) names.push_back(line);
  return names;
}

/// Names become HDF5 links and XML attributes: non-empty, no '/', no control characters.
void check_name(const std::string& name, std::string_view what, const Ctx& ctx, std::string_view object) {
  bool ok = !name.empty() && name != "." && name != "..";
  for (const char c : name) ok = ok && c != '/' && static_cast<unsigned char>(c) >= 0x20;
  if (!ok) ctx.fail(object, fmt::format("{} '{}' must be non-empty, without '/' or control characters", what, name));
}

void write_field(hid_t group, const FieldView& f, const Ctx& ctx, const std::string& path) {
  const bool f64 = f.type == FieldType::Float64;
  const hsize_t dims[2] = {static_cast<hsize_t>(f.count), static_cast<hsize_t>(f.components)};
  Hid space = checked(H5Screate_simple(f.components == 1 ? 1 : 2, dims, nullptr), &H5Sclose, ctx, path,
                      "cannot create a dataspace");
  Hid dset = checked(H5Dcreate2(group, f.name.c_str(), f64 ? H5T_IEEE_F64LE : H5T_STD_I32LE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT),
                     &H5Dclose, ctx, path, "cannot create dataset");
  if (f.size() > 0) {
    const void* src = f.data;
    std::vector<double> row_major;
    if (f.column_major) {
      row_major.resize(f.size());
      transpose_blocks(static_cast<const double*>(f.data), row_major.data(), f.count,
                       matrix_side(f.name, f.components));
      src = row_major.data();
    }
    checked(H5Dwrite(dset, f64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, src), ctx, path,
            "cannot write dataset");
  }
  dset.close(ctx, path);
}

BlockInfo write_block(hid_t parent, std::string_view parent_path, const ParticleBlock& b, const Ctx& ctx) {
  const std::string gpath = join_path(parent_path, b.name);
  check_name(b.name, "particle set name", ctx, gpath);
  BlockInfo info{b.name, b.fields.empty() ? 0 : b.fields.front().count, {}};
  Hid group = detail::create_group(parent, b.name, ctx, gpath);
  std::vector<std::string> names;
  for (const auto& f : b.fields) {
    const std::string path = join_path(gpath, f.name);
    check_name(f.name, "field name", ctx, path);
    for (const auto& n : names)
      if (n == f.name) ctx.fail(path, "field name is used twice in the set");
    if (f.count != info.count)
      ctx.fail(path, fmt::format("field has {} particles, but field '{}' of the same set has {}", f.count,
                                 b.fields.front().name, info.count));
    if (f.components < 1) ctx.fail(path, fmt::format("field has {} components", f.components));
    if (f.size() > 0 && f.data == nullptr) ctx.fail(path, "field has no data");
    if (f.column_major) {
      const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(f.components))));
      if (f.type != FieldType::Float64 || k * k != f.components)
        ctx.fail(path, "a column-major field must be float64 with a square number of components");
    }
    write_field(group, f, ctx, path);
    names.push_back(f.name);
    info.fields.push_back({f.name, f.type, f.components});
  }
  detail::write_attr(group, "count", static_cast<std::int64_t>(info.count), ctx, gpath);
  detail::write_attr(group, "fields", join_names(names), ctx, gpath);
  group.close(ctx, gpath);
  return info;
}

std::vector<BlockInfo> write_blocks(hid_t parent, std::string_view path, const std::vector<ParticleBlock>& blocks,
                                    const Ctx& ctx) {
  std::vector<BlockInfo> infos;
  std::set<std::string> seen;
  std::vector<std::string> names;
  for (const auto& b : blocks) {
    if (!seen.insert(b.name).second) ctx.fail(join_path(path, b.name), "particle set name is used twice");
    infos.push_back(write_block(parent, path, b, ctx));
    names.push_back(b.name);
  }
  detail::write_attr(parent, "sets", join_names(names), ctx, path);
  return infos;
}

FieldData read_field(hid_t group, const std::string& name, const std::string& path, std::size_t count, bool with_data,
                     const Ctx& ctx) {
  const htri_t exists = H5Lexists(group, name.c_str(), H5P_DEFAULT);
  if (exists < 0) ctx.fail_hdf5(path, "cannot look up dataset");
  if (exists == 0) ctx.fail(path, "dataset is missing");
  Hid dset = checked(H5Dopen2(group, name.c_str(), H5P_DEFAULT), &H5Dclose, ctx, path, "cannot open dataset");
  Hid space = checked(H5Dget_space(dset), &H5Sclose, ctx, path, "cannot get the dataset shape");
  Hid type = checked(H5Dget_type(dset), &H5Tclose, ctx, path, "cannot get the dataset type");
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 1 || rank > 2) ctx.fail(path, fmt::format("dataset has rank {}, expected 1 or 2", rank));
  hsize_t dims[2] = {0, 1};
  checked(H5Sget_simple_extent_dims(space, dims, nullptr), ctx, path, "cannot get the dataset shape");
  const std::string shape = rank == 1 ? fmt::format("[{}]", dims[0]) : fmt::format("[{}, {}]", dims[0], dims[1]);
  if (dims[0] != count || dims[1] < 1 || dims[1] > 1024)
    ctx.fail(path, fmt::format("dataset has shape {}, expected [{}] or [{}, components]", shape, count, count));

  FieldData f{name, FieldType::Float64, count, static_cast<int>(dims[1]), {}, {}};
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  if (cls == H5T_INTEGER && size == 4 && H5Tget_sign(type) == H5T_SGN_2)
    f.type = FieldType::Int32;
  else if (cls != H5T_FLOAT || size != 8)
    ctx.fail(path, "dataset type is neither float64 nor int32");
  if (!with_data || f.count == 0) return f;
  herr_t rc = 0;
  if (f.type == FieldType::Float64) {
    f.f64.resize(f.count * dims[1]);
    rc = H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.f64.data());
  } else {
    f.i32.resize(f.count * dims[1]);
    rc = H5Dread(dset, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.i32.data());
  }
  checked(rc, ctx, path, "cannot read dataset");
  return f;
}

BlockData read_block(hid_t parent, std::string_view parent_path, const std::string& name, bool with_data,
                     const Ctx& ctx) {
  const std::string gpath = join_path(parent_path, name);
  Hid group = detail::open_group(parent, name, ctx, gpath);
  const std::int64_t count = detail::read_i64_attr(group, "count", ctx, gpath);
  if (count < 0) ctx.fail(gpath, fmt::format("attribute 'count' is negative ({})", count));
  BlockData b{name, static_cast<std::size_t>(count), {}};
  for (const auto& f : split_names(detail::read_string_attr(group, "fields", ctx, gpath)))
    b.fields.push_back(read_field(group, f, join_path(gpath, f), b.count, with_data, ctx));
  return b;
}

std::vector<BlockData> read_blocks(hid_t parent, std::string_view path, bool with_data, const Ctx& ctx) {
  std::vector<BlockData> blocks;
  for (const auto& name : split_names(detail::read_string_attr(parent, "sets", ctx, path)))
    blocks.push_back(read_block(parent, path, name, with_data, ctx));
  return blocks;
}

Hid file_access(const Ctx& ctx) {
  Hid fapl = checked(H5Pcreate(H5P_FILE_ACCESS), &H5Pclose, ctx, "", "cannot create file access properties");
#if H5_VERSION_GE(1, 10, 7)
  // Lock the file, but work on file systems without locks (some network mounts).
  checked(H5Pset_file_locking(fapl, true, true), ctx, "", "cannot set file locking");
#endif
  return fapl;
}

/// Write a file through `ctx.file + ".tmp"`; `body(file)` fills it. The target is replaced only
/// once the temporary is complete, closed and synced; on any error the temporary is removed.
template <class Body>
void write_atomically(const Ctx& ctx, Body&& body) {
  const fs::path tmp = detail::temporary_path(ctx.file);
  try {
    Hid fapl = file_access(ctx);
    Hid file = checked(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), &H5Fclose, ctx, "",
                       fmt::format("cannot create '{}'", tmp.string()));
    body(file.get());
    file.close(ctx, "/");
    detail::commit_file(tmp, ctx.file);
  } catch (...) {
    detail::discard_file(tmp);
    throw;
  }
}

void write_header(hid_t file, const char* format, double time, std::int64_t step, const Ctx& ctx) {
  detail::write_attr(file, "format", std::string(format), ctx, "/");
  detail::write_attr(file, "version", format_version, ctx, "/");
  detail::write_attr(file, "time", time, ctx, "/");
  detail::write_attr(file, "step", step, ctx, "/");
}

/// Open an existing file of `format` for reading.
Hid open_for_reading(const Ctx& ctx, const char* format) {
  std::error_code ec;
  if (!fs::exists(ctx.file, ec)) ctx.fail("", "file does not exist");
  if (!fs::is_regular_file(ctx.file, ec)) ctx.fail("", "is not a regular file");
  Hid fapl = file_access(ctx);
  Hid file =
      checked(H5Fopen(ctx.file.c_str(), H5F_ACC_RDONLY, fapl), &H5Fclose, ctx, "", "cannot open the file as HDF5");
  const std::string found = detail::read_string_attr(file, "format", ctx, "/");
  if (found != format) ctx.fail("/", fmt::format("file format is '{}', expected '{}'", found, format));
  const std::int64_t version = detail::read_i64_attr(file, "version", ctx, "/");
  if (version < 1 || version > format_version)
    ctx.fail("/",
             fmt::format("format version {} is not supported (this build reads 1 to {})", version, format_version));
  return file;
}

const BlockData& find_block(const std::vector<BlockData>& blocks, std::string_view name, const char* kind) {
  for (const auto& b : blocks)
    if (b.name == name) return b;
  throw IoError(fmt::format("{} has no particle set '{}'", kind, name));
}

}  // namespace

const BlockData& Snapshot::block(std::string_view name) const { return find_block(blocks, name, "snapshot"); }
const BlockData& Checkpoint::block(std::string_view name) const { return find_block(blocks, name, "checkpoint"); }

SnapshotEntry write_snapshot(const fs::path& path, double time, std::int64_t step,
                             const std::vector<ParticleBlock>& blocks) {
  const detail::QuietHdf5 quiet;
  const Ctx ctx{"snapshot", path};
  SnapshotEntry entry{path, time, step, {}};
  write_atomically(ctx, [&](hid_t file) {
    write_header(file, snapshot_format, time, step, ctx);
    entry.blocks = write_blocks(file, "/", blocks, ctx);
  });
  return entry;
}

Snapshot read_snapshot(const fs::path& path) {
  const detail::QuietHdf5 quiet;
  const Ctx ctx{"snapshot", path};
  Hid file = open_for_reading(ctx, snapshot_format);
  Snapshot s;
  s.time = detail::read_f64_attr(file, "time", ctx, "/");
  s.step = detail::read_i64_attr(file, "step", ctx, "/");
  s.blocks = read_blocks(file, "/", true, ctx);
  return s;
}

SnapshotEntry read_snapshot_entry(const fs::path& path) {
  const detail::QuietHdf5 quiet;
  const Ctx ctx{"snapshot", path};
  Hid file = open_for_reading(ctx, snapshot_format);
  SnapshotEntry e{
      path, detail::read_f64_attr(file, "time", ctx, "/"), detail::read_i64_attr(file, "step", ctx, "/"), {}};
  for (const auto& b : read_blocks(file, "/", false, ctx)) {
    BlockInfo info{b.name, b.count, {}};
    for (const auto& f : b.fields) info.fields.push_back({f.name, f.type, f.components});
    e.blocks.push_back(std::move(info));
  }
  return e;
}

void write_checkpoint(const fs::path& path, const CheckpointHeader& header, const std::vector<ParticleBlock>& blocks) {
  const detail::QuietHdf5 quiet;
  const Ctx ctx{"checkpoint", path};
  write_atomically(ctx, [&](hid_t file) {
    write_header(file, checkpoint_format, header.time, header.step, ctx);
    Hid particles = detail::create_group(file, "particles", ctx, "/particles");
    write_blocks(particles, "/particles", blocks, ctx);
    particles.close(ctx, "/particles");

    Hid reals = detail::create_group(file, "reals", ctx, "/reals");
    for (const auto& [name, value] : header.reals) {
      check_name(name, "real name", ctx, "/reals");
      detail::write_attr(reals, name.c_str(), value, ctx, "/reals");
    }
    reals.close(ctx, "/reals");
    Hid integers = detail::create_group(file, "integers", ctx, "/integers");
    for (const auto& [name, value] : header.integers) {
      check_name(name, "integer name", ctx, "/integers");
      detail::write_attr(integers, name.c_str(), value, ctx, "/integers");
    }
    integers.close(ctx, "/integers");
    Hid strings = detail::create_group(file, "strings", ctx, "/strings");
    for (const auto& [name, value] : header.strings) {
      check_name(name, "string name", ctx, join_path("/strings", name));
      detail::write_string_dataset(strings, name, value, ctx, "/strings");
    }
    strings.close(ctx, "/strings");
  });
}

void write_checkpoint(const fs::path& path, const Checkpoint& checkpoint) {
  std::vector<ParticleBlock> views;
  views.reserve(checkpoint.blocks.size());
  for (const auto& b : checkpoint.blocks) views.push_back(view(b));
  write_checkpoint(path, static_cast<const CheckpointHeader&>(checkpoint), views);
}

Checkpoint read_checkpoint(const fs::path& path) {
  const detail::QuietHdf5 quiet;
  const Ctx ctx{"checkpoint", path};
  Hid file = open_for_reading(ctx, checkpoint_format);
  Checkpoint c;
  c.time = detail::read_f64_attr(file, "time", ctx, "/");
  c.step = detail::read_i64_attr(file, "step", ctx, "/");
  {
    Hid particles = detail::open_group(file, "particles", ctx, "/particles");
    c.blocks = read_blocks(particles, "/particles", true, ctx);
  }
  {
    Hid reals = detail::open_group(file, "reals", ctx, "/reals");
    for (const auto& name : detail::attribute_names(reals, ctx, "/reals"))
      c.reals[name] = detail::read_f64_attr(reals, name.c_str(), ctx, "/reals");
  }
  {
    Hid integers = detail::open_group(file, "integers", ctx, "/integers");
    for (const auto& name : detail::attribute_names(integers, ctx, "/integers"))
      c.integers[name] = detail::read_i64_attr(integers, name.c_str(), ctx, "/integers");
  }
  {
    Hid strings = detail::open_group(file, "strings", ctx, "/strings");
    for (const auto& name : detail::link_names(strings, ctx, "/strings"))
      c.strings[name] = detail::read_string_dataset(strings, name, ctx, "/strings");
  }
  return c;
}

}  // namespace sph::io
