/// The XDMF 3 sidecar of a snapshot series (declared in sph/io/hdf5_io.hpp). Plain text: no HDF5 here.
#include <sph/io/hdf5_io.hpp>
#include <sph/io/xml.hpp>

#include "atomic_file.hpp"

#include <fmt/format.h>

#include <system_error>

namespace sph::io {

namespace fs = std::filesystem;

namespace {

/// Path of `file` as the XDMF file (in `dir`) references it: relative where possible, '/'-separated.
std::string reference_path(const fs::path& file, const fs::path& dir) {
  std::error_code ec;
  const fs::path base = dir.empty() ? fs::current_path(ec) : dir;
  fs::path rel = ec ? fs::path() : fs::relative(file, base, ec);
  if (ec || rel.empty()) rel = fs::absolute(file, ec);
  return rel.generic_string();
}

std::string attribute_type(int components, int dim) {
  if (components == 1) return "Scalar";
  if (components == dim) return "Vector";
  if (components == 9) return "Tensor";
  if (components == 6) return "Tensor6";
  return "Matrix";
}

std::string data_item(std::size_t count, const FieldInfo& f, const std::string& h5, const std::string& set,
                      int indent) {
  const std::string dims = f.components == 1 ? fmt::format("{}", count) : fmt::format("{} {}", count, f.components);
  const bool f64 = f.type == FieldType::Float64;
  return fmt::format(
      "{:{}}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/{}/{}</DataItem>\n", "",
      indent, dims, f64 ? "Float" : "Int", f64 ? 8 : 4, xml_escape(h5), xml_escape(set), xml_escape(f.name));
}

}  // namespace

void write_xdmf(const fs::path& xdmf_path, const std::vector<SnapshotEntry>& series, int dim,
                const std::string& position_field) {
  const auto fail = [&](std::string_view message) {
    throw IoError(fmt::format("xdmf '{}': {}", xdmf_path.string(), message));
  };
  if (dim != 2 && dim != 3) fail(fmt::format("dimension {} is not supported (2 or 3)", dim));
  const fs::path dir = xdmf_path.parent_path();

  std::string out =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<Xdmf Version=\"3.0\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& entry : series) {
    const std::string h5 = reference_path(entry.file, dir);
    if (h5.find(':') != std::string::npos)
      fail(fmt::format("snapshot path '{}' contains ':', which XDMF cannot reference", h5));
    out +=
        fmt::format("      <Grid Name=\"step_{}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n", entry.step);
    out += fmt::format("        <Time Value=\"{}\"/>\n", entry.time);
    for (const auto& block : entry.blocks) {
      if (block.count == 0) continue;  // ParaView cannot read empty arrays
      const FieldInfo* position = nullptr;
      for (const auto& f : block.fields)
        if (f.name == position_field) position = &f;
      if (position == nullptr || position->type != FieldType::Float64 || position->components != dim)
        fail(fmt::format("snapshot '{}', set '{}': needs a float64 field '{}' with {} components for the geometry",
                         entry.file.string(), block.name, position_field, dim));
      out += fmt::format("        <Grid Name=\"{}\" GridType=\"Uniform\">\n", xml_escape(block.name));
      out += fmt::format(
          "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\"/>\n",
          block.count);
      out += fmt::format("          <Geometry GeometryType=\"{}\">\n", dim == 2 ? "XY" : "XYZ");
      out += data_item(block.count, *position, h5, block.name, 12);
      out += "          </Geometry>\n";
      for (const auto& f : block.fields) {
        if (&f == position) continue;
        out += fmt::format("          <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n",
                           xml_escape(f.name), attribute_type(f.components, dim));
        out += data_item(block.count, f, h5, block.name, 12);
        out += "          </Attribute>\n";
      }
      out += "        </Grid>\n";
    }
    out += "      </Grid>\n";
  }
  out +=
      "    </Grid>\n"
      "  </Domain>\n"
      "</Xdmf>\n";
  detail::write_text_atomically(xdmf_path, out, "xdmf");
}

}  // namespace sph::io
