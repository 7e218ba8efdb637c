// XDMF sidecar of a snapshot series: XML structure, references checked against the HDF5 files by
// scripts/check_xdmf.py (when /usr/bin/python3 has h5py), atomic rewrite, and rebuild after a restart.
#include <sph/core/types.hpp>
#include <sph/io/hdf5_io.hpp>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using sph::io::IoError;
using ::testing::HasSubstr;
using ::testing::Not;

class Xdmf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("sph_xdmf_{}_{}", ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Write `steps` snapshots of a soil set (4 + step particles), a wall set (3) and an empty set.
  template <int Dim>
  std::vector<sph::io::SnapshotEntry> write_series(int steps, std::size_t soil_extra = 0) {
    std::vector<sph::io::SnapshotEntry> series;
    for (int s = 0; s < steps; ++s) {
      const auto n = static_cast<std::size_t>(4 + s) + soil_extra;
      std::vector<sph::Vec<Dim>> x(n, sph::Vec<Dim>::Constant(0.5 * s)), v(n, sph::Vec<Dim>::Ones()), xw(3);
      std::vector<double> rho(n, 2000.0), empty;
      std::vector<sph::Tensor3> stress(n, sph::Tensor3::Identity());
      std::vector<std::int32_t> id(n, 1);
      using sph::io::view;
      series.push_back(sph::io::write_snapshot(
          dir_ / "out" / fmt::format("snap_{:06d}.h5", s), 0.5 * s, 10 * s,
          {{"soil", {view("x", x), view("v", v), view("rho", rho), view("stress", stress), view("id", id)}},
           {"walls", {view("x", xw)}},
           {"empty", {view("rho", empty)}}}));
    }
    return series;
  }
  fs::path dir_;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

/// "" if every element is closed in order, else what is wrong (a structural check without a parser).
std::string check_nesting(const std::string& xml) {
  std::vector<std::string> open;
  for (auto i = xml.find('<'); i != std::string::npos; i = xml.find('<', i)) {
    const auto j = xml.find('>', i);
    if (j == std::string::npos) return "unterminated tag";
    const std::string tag = xml.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag.empty() || tag.front() == '?' || tag.front() == '!') continue;
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "unexpected </" + tag.substr(1) + ">";
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

fs::path check_script() {
  return fs::absolute(fs::path(__FILE__)).parent_path().parent_path().parent_path() / "scripts" / "check_xdmf.py";
}

/// Whether scripts/check_xdmf.py can run here (/usr/bin/python3 with h5py).
bool can_run_check_script() {
  return fs::exists("/usr/bin/python3") && fs::exists(check_script()) &&
         std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0;
}

struct ScriptResult {
  int status;
  std::string output;
};

/// Exit status and output of scripts/check_xdmf.py on `xdmf`.
ScriptResult run_check_script(const fs::path& xdmf) {
  const fs::path log = xdmf.string() + ".log";
  const std::string cmd =
      fmt::format("/usr/bin/python3 '{}' '{}' >'{}' 2>&1", check_script().string(), xdmf.string(), log.string());
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : 128, read_text(log)};
}

TEST_F(Xdmf, SeriesOf2DSnapshotsHasTheXdmfStructure) {
  const auto series = write_series<2>(3);
  const fs::path xdmf = dir_ / "series.xdmf";
  sph::io::write_xdmf(xdmf, series, 2);
  EXPECT_FALSE(fs::exists(xdmf.string() + ".tmp"));
  const std::string text = read_text(xdmf);

  EXPECT_EQ(check_nesting(text), "") << text;
  EXPECT_THAT(text, HasSubstr("<Xdmf Version=\"3.0\">"));
  EXPECT_EQ(count(text, "CollectionType=\"Temporal\""), 1u);
  EXPECT_EQ(count(text, "CollectionType=\"Spatial\""), 3u);
  EXPECT_EQ(count(text, "GridType=\"Uniform\""), 6u);  // the empty set is left out
  EXPECT_THAT(text, Not(HasSubstr("empty")));
  EXPECT_THAT(text, HasSubstr("<Time Value=\"0.5\"/>"));
  EXPECT_THAT(text, HasSubstr("TopologyType=\"Polyvertex\" NumberOfElements=\"5\""));
  EXPECT_EQ(count(text, "GeometryType=\"XY\""), 6u);
  EXPECT_THAT(text, HasSubstr("<DataItem Dimensions=\"5 2\" NumberType=\"Float\" Precision=\"8\" "
                              "Format=\"HDF\">out/snap_000001.h5:/soil/x</DataItem>"));
  EXPECT_THAT(text, HasSubstr("<Attribute Name=\"v\" AttributeType=\"Vector\" Center=\"Node\">"));
  EXPECT_THAT(text, HasSubstr("<Attribute Name=\"stress\" AttributeType=\"Tensor\" Center=\"Node\">"));
  EXPECT_THAT(text, HasSubstr("Dimensions=\"6 9\""));
  EXPECT_THAT(text, HasSubstr("<DataItem Dimensions=\"6\" NumberType=\"Int\" Precision=\"4\" "
                              "Format=\"HDF\">out/snap_000002.h5:/soil/id</DataItem>"));
  EXPECT_THAT(text, Not(HasSubstr("Name=\"x\"")));  // the position is the geometry, not an attribute
}

TEST_F(Xdmf, CheckScriptAcceptsSeriesIn2DAnd3D) {
  if (!can_run_check_script()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py and " << check_script();
  sph::io::write_xdmf(dir_ / "two.xdmf", write_series<2>(3), 2);
  auto r = run_check_script(dir_ / "two.xdmf");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("OK (3 steps, 18 datasets checked)"));
  fs::remove_all(dir_ / "out");
  fs::create_directories(dir_ / "out");
  const fs::path three = dir_ / "out" / "three.xdmf";  // next to its files
  sph::io::write_xdmf(three, write_series<3>(2), 3);
  EXPECT_THAT(read_text(three), HasSubstr(">snap_000001.h5:/soil/x<"));
  EXPECT_THAT(read_text(three), HasSubstr("GeometryType=\"XYZ\""));
  r = run_check_script(three);
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(Xdmf, CheckScriptRejectsMismatches) {
  if (!can_run_check_script()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py and " << check_script();
  const auto series = write_series<2>(2);
  sph::io::write_xdmf(dir_ / "s.xdmf", series, 2);
  write_series<2>(2, 1);  // the files now hold one more soil particle than the XDMF declares
  auto r = run_check_script(dir_ / "s.xdmf");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, HasSubstr("out/snap_000000.h5:/soil/x has shape (5, 2), XDMF declares (4, 2)"));

  fs::remove(dir_ / "out" / "snap_000001.h5");
  r = run_check_script(dir_ / "s.xdmf");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, HasSubstr("snap_000001.h5"));

  const std::string text = read_text(dir_ / "s.xdmf");
  std::ofstream(dir_ / "cut.xdmf") << text.substr(0, text.size() / 2);
  r = run_check_script(dir_ / "cut.xdmf");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, HasSubstr("XML"));
}

TEST_F(Xdmf, SeriesCanBeRebuiltFromTheFilesAfterARestart) {
  const auto series = write_series<3>(3);
  sph::io::write_xdmf(dir_ / "a.xdmf", series, 3);
  std::vector<sph::io::SnapshotEntry> rebuilt;
  for (const auto& e : series) rebuilt.push_back(sph::io::read_snapshot_entry(e.file));
  EXPECT_EQ(rebuilt, series);
  sph::io::write_xdmf(dir_ / "b.xdmf", rebuilt, 3);
  EXPECT_EQ(read_text(dir_ / "a.xdmf"), read_text(dir_ / "b.xdmf"));
}

TEST_F(Xdmf, RejectsBadInputAndKeepsTheOldFile) {
  const auto series = write_series<2>(2);
  const fs::path xdmf = dir_ / "s.xdmf";
  sph::io::write_xdmf(xdmf, series, 2);
  const std::string good = read_text(xdmf);
  const auto error_of = [&](auto&& f) -> std::string {
    try {
      f();
    } catch (const IoError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(error_of([&] { sph::io::write_xdmf(xdmf, series, 1); }), HasSubstr("dimension 1"));
  EXPECT_THAT(error_of([&] { sph::io::write_xdmf(xdmf, series, 3); }), HasSubstr("set 'soil'"));
  EXPECT_THAT(error_of([&] { sph::io::write_xdmf(xdmf, series, 2, "position"); }), HasSubstr("'position'"));
  auto odd = series;
  odd[0].file = dir_ / "a:b.h5";
  EXPECT_THAT(error_of([&] { sph::io::write_xdmf(xdmf, odd, 2); }), HasSubstr("':'"));
  EXPECT_EQ(read_text(xdmf), good);
  EXPECT_THAT(error_of([&] { sph::io::write_xdmf(dir_ / "no" / "s.xdmf", series, 2); }), HasSubstr("cannot create"));
}

}  // namespace
