#pragma once
/// HDF5 snapshots with an XDMF sidecar for ParaView, and bit-exact HDF5 checkpoints.
///
/// Snapshot file (one per output step):
///   /                 attributes format = "sph-geo snapshot", version, time (f64), step (i64), sets
///   /<set>            one group per particle set; attributes count (i64), fields
///   /<set>/<field>    float64 or int32, shape [count] or [count, components], row-major
/// `sets` and `fields` are newline-separated names in write order; a reader checks that every listed
/// group and dataset exists with the shape the counts imply.
///
/// Checkpoint file: format = "sph-geo checkpoint"; the particle sets under /particles/<set>/<field>;
/// /reals (f64 attributes) and /integers (i64 attributes) hold integrator state; /strings/<name> are
/// string datasets (case-file text, metadata; no size limit). Float64 data are stored as they are in
/// memory, so a restart is bit-identical.
///
/// Every file is written to `path + ".tmp"` and renamed onto `path` after it is complete and synced,
/// so a crash or an error while writing leaves an existing file intact. All errors are `IoError`s
/// naming the file and the group or dataset; HDF5's own error printing is silenced while these
/// functions run. Not thread-safe (the HDF5 library is serial): call from one thread.
///
/// Typical use in a time loop, and on restart:
///   series.push_back(write_snapshot(fmt::format("out/snap_{:06d}.h5", k), t, step, blocks));
///   write_xdmf("out/series.xdmf", series, Dim);   // ParaView can open the series at any time
///   write_checkpoint("out/checkpoint.h5", header, blocks);
///   ...
///   Checkpoint ck = read_checkpoint("out/checkpoint.h5");
///   soil.resize(static_cast<Index>(ck.block("soil").count));
///   restore(ck.blocks, {"soil", {mutable_view("x", soil.x), mutable_view("rho", soil.rho)}});
///   series = {read_snapshot_entry(...) for each snapshot with step <= ck.step};
#include <sph/io/fields.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sph::io {

/// Shape of a stored field, without its values.
struct FieldInfo {
  std::string name;
  FieldType type = FieldType::Float64;
  int components = 1;
  bool operator==(const FieldInfo&) const = default;
};

struct BlockInfo {
  std::string name;
  std::size_t count = 0;
  std::vector<FieldInfo> fields;
  bool operator==(const BlockInfo&) const = default;
};

/// One step of an output series: what the XDMF file needs to reference a snapshot.
struct SnapshotEntry {
  std::filesystem::path file;  ///< the .h5 file
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<BlockInfo> blocks;
  bool operator==(const SnapshotEntry&) const = default;
};

struct Snapshot {
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<BlockData> blocks;

  const BlockData& block(std::string_view name) const;  ///< throws IoError if absent
};

/// Everything a checkpoint holds besides the particle sets.
struct CheckpointHeader {
  double time = 0.0;
  std::int64_t step = 0;
  std::map<std::string, double> reals;           ///< e.g. dt, dt_previous
  std::map<std::string, std::int64_t> integers;  ///< e.g. counters, next output index
  std::map<std::string, std::string> strings;    ///< e.g. "case_file" -> the TOML text
};

struct Checkpoint : CheckpointHeader {
  std::vector<BlockData> blocks;

  const BlockData& block(std::string_view name) const;  ///< throws IoError if absent
};

/// Write one snapshot file atomically; returns its entry for `write_xdmf`. Set names must be unique,
/// field names unique within a set, names non-empty without '/' or newlines, and all fields of a set
/// must have the same count (a set may have 0 particles).
SnapshotEntry write_snapshot(const std::filesystem::path& path, double time, std::int64_t step,
                             const std::vector<ParticleBlock>& blocks);

/// Read a whole snapshot back (values bit-identical to what was written, tensors row-major).
Snapshot read_snapshot(const std::filesystem::path& path);

/// Read only the layout of a snapshot (to rebuild a series after a restart).
SnapshotEntry read_snapshot_entry(const std::filesystem::path& path);

/// Write an XDMF 3 file for a series of snapshots, atomically. One temporal collection; per step a
/// spatial collection with one Polyvertex grid per non-empty set (ParaView cannot read empty
/// arrays, so sets with 0 particles are left out of that step). Geometry is the field
/// `position_field` (components = dim, XY or XYZ); every other field becomes a node attribute:
/// 1 component Scalar, dim Vector, 9 Tensor, 6 Tensor6, anything else Matrix. Data items reference
/// `file.h5:/set/field` with the file path relative to the XDMF file's folder. dim must be 2 or 3.
void write_xdmf(const std::filesystem::path& xdmf_path, const std::vector<SnapshotEntry>& series, int dim,
                const std::string& position_field = "x");

/// Write a checkpoint atomically, with the particle sets given as views (no copy).
void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const std::vector<ParticleBlock>& blocks);
/// Write a checkpoint atomically (`checkpoint.blocks` as the particle sets).
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

/// Read a checkpoint; a missing file, group, dataset or attribute, or a wrong shape or type, throws.
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace sph::io
