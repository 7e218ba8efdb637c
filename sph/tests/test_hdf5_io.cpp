// HDF5 snapshots and checkpoints: bit-exact round trips, atomic writes, and errors naming the dataset.
#include <sph/core/particle_set.hpp>
#include <sph/core/types.hpp>
#include <sph/io/hdf5_io.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using sph::Tensor3;
using sph::Vec;
using sph::io::IoError;
using ::testing::HasSubstr;

class Hdf5Io : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("sph_hdf5_") + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

/// Random bit patterns: every double class appears (NaNs with payloads, denormals, infinities, -0).
template <class T>
void fill_bits(T* data, std::size_t bytes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto* p = reinterpret_cast<unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; i += 8) {
    const std::uint64_t r = rng();
    std::memcpy(p + i, &r, std::min<std::size_t>(8, bytes - i));
  }
}

template <int Dim>
struct TestSet {
  std::vector<Vec<Dim>> x, v;
  std::vector<double> rho;
  std::vector<Tensor3> stress;
  std::vector<std::int32_t> id;

  TestSet(std::size_t n, std::uint64_t seed) : x(n), v(n), rho(n), stress(n), id(n) {
    fill_bits(x.data(), n * sizeof(Vec<Dim>), seed);
    fill_bits(v.data(), n * sizeof(Vec<Dim>), seed + 1);
    fill_bits(rho.data(), n * sizeof(double), seed + 2);
    fill_bits(stress.data(), n * sizeof(Tensor3), seed + 3);
    fill_bits(id.data(), n * sizeof(std::int32_t), seed + 4);
  }
  sph::io::ParticleBlock block(std::string name) const {
    using sph::io::view;
    return {std::move(name), {view("x", x), view("v", v), view("rho", rho), view("stress", stress), view("id", id)}};
  }
  sph::io::MutableParticleBlock mutable_block(std::string name) {
    using sph::io::mutable_view;
    return {std::move(name),
            {mutable_view("x", x), mutable_view("v", v), mutable_view("rho", rho), mutable_view("stress", stress),
             mutable_view("id", id)}};
  }
};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <int Dim>
void expect_same(const TestSet<Dim>& a, const TestSet<Dim>& b) {
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.v, b.v));
  EXPECT_TRUE(same_bits(a.rho, b.rho));
  EXPECT_TRUE(same_bits(a.stress, b.stress));
  EXPECT_TRUE(same_bits(a.id, b.id));
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError thrown";
  return {};
}

bool have_h5py() { return std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0; }

template <int Dim>
void snapshot_round_trip(const fs::path& file) {
  const TestSet<Dim> soil(37, 10), water(5, 20), walls(0, 30);
  const auto entry =
      sph::io::write_snapshot(file, 1.25, 42, {soil.block("soil"), water.block("water"), walls.block("walls")});
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  const auto s = sph::io::read_snapshot(file);
  EXPECT_EQ(s.time, 1.25);
  EXPECT_EQ(s.step, 42);
  ASSERT_EQ(s.blocks.size(), 3u);
  EXPECT_EQ(s.blocks[0].name, "soil");
  EXPECT_EQ(s.blocks[1].name, "water");
  EXPECT_EQ(s.blocks[2].name, "walls");
  EXPECT_EQ(s.block("walls").count, 0u);
  const auto& x = s.block("soil").field("x");
  EXPECT_EQ(x.components, Dim);
  EXPECT_EQ(s.block("soil").field("stress").components, 9);
  EXPECT_EQ(s.block("soil").field("id").type, sph::io::FieldType::Int32);

  for (const auto* src : {&soil, &water, &walls}) {
    const std::string name = src == &soil ? "soil" : src == &water ? "water" : "walls";
    TestSet<Dim> back(s.block(name).count, 99);
    sph::io::restore(s.blocks, back.mutable_block(name));
    expect_same(*src, back);
  }
  EXPECT_EQ(sph::io::read_snapshot_entry(file), entry);
}

TEST_F(Hdf5Io, SnapshotRoundTrip2DIsBitExact) { snapshot_round_trip<2>(dir_ / "snap2.h5"); }
TEST_F(Hdf5Io, SnapshotRoundTrip3DIsBitExact) { snapshot_round_trip<3>(dir_ / "snap3.h5"); }

TEST_F(Hdf5Io, TensorsAreStoredRowMajor) {
  std::vector<Tensor3> t(2);
  t[0] << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  t[1] = t[0].transpose() * 10.0;
  sph::io::write_snapshot(dir_ / "t.h5", 0.0, 0, {{"s", {sph::io::view("L", t)}}});
  const auto s = sph::io::read_snapshot(dir_ / "t.h5");
  const auto& f = s.block("s").field("L").f64;
  ASSERT_EQ(f.size(), 18u);
  for (int p = 0; p < 2; ++p)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(f[static_cast<std::size_t>(9 * p + 3 * r + c)], t[p](r, c));
  std::vector<Tensor3> back(2);
  sph::io::restore(s.blocks, {"s", {sph::io::mutable_view("L", back)}});
  EXPECT_TRUE(same_bits(t, back));
}

TEST_F(Hdf5Io, EmptySnapshotsAndEmptySetsWork) {
  sph::io::write_snapshot(dir_ / "none.h5", 0.5, 1, {});
  const auto none = sph::io::read_snapshot(dir_ / "none.h5");
  EXPECT_EQ(none.step, 1);
  EXPECT_TRUE(none.blocks.empty());

  const std::vector<double> empty;
  sph::io::write_snapshot(dir_ / "empty.h5", 0.0, 0, {{"a", {sph::io::view("rho", empty)}}, {"b", {}}});
  const auto s = sph::io::read_snapshot(dir_ / "empty.h5");
  ASSERT_EQ(s.blocks.size(), 2u);
  EXPECT_EQ(s.block("a").count, 0u);
  EXPECT_TRUE(s.block("a").field("rho").f64.empty());
  EXPECT_TRUE(s.block("b").fields.empty());
}

TEST_F(Hdf5Io, FailedWriteLeavesExistingFileIntact) {
  const fs::path file = dir_ / "snap.h5";
  const TestSet<2> soil(10, 1);
  sph::io::write_snapshot(file, 1.0, 1, {soil.block("soil")});
  const std::string good = file_bytes(file);

  // A count mismatch in the second set throws mid-write, after the temporary file was started.
  auto bad = soil.block("water");
  const std::vector<double> short_rho(9, 1.0);
  bad.fields[2] = sph::io::view("rho", short_rho);
  const std::string msg = error_of([&] { sph::io::write_snapshot(file, 2.0, 2, {soil.block("soil"), bad}); });
  EXPECT_THAT(msg, HasSubstr(file.string()));
  EXPECT_THAT(msg, HasSubstr("/water/rho"));
  EXPECT_EQ(file_bytes(file), good);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));

  // The temporary cannot be created (a folder is in its way).
  fs::create_directory(file.string() + ".tmp");
  EXPECT_THAT(error_of([&] { sph::io::write_snapshot(file, 2.0, 2, {soil.block("soil")}); }), HasSubstr(".tmp"));
  EXPECT_EQ(file_bytes(file), good);
  EXPECT_EQ(sph::io::read_snapshot(file).step, 1);
}

TEST_F(Hdf5Io, RejectsBadNamesAndShapes) {
  const TestSet<2> a(3, 1);
  const fs::path file = dir_ / "s.h5";
  EXPECT_THAT(error_of([&] {
                sph::io::write_snapshot(file, 0, 0, {a.block("soil"), a.block("soil")});
              }),
              HasSubstr("used twice"));
  EXPECT_THAT(error_of([&] { sph::io::write_snapshot(file, 0, 0, {a.block("so/il")}); }), HasSubstr("'so/il'"));
  EXPECT_THAT(error_of([&] { sph::io::write_snapshot(file, 0, 0, {a.block("")}); }), HasSubstr("non-empty"));
  auto dup = a.block("soil");
  dup.fields.push_back(sph::io::view("rho", a.rho));
  EXPECT_THAT(error_of([&] { sph::io::write_snapshot(file, 0, 0, {dup}); }), HasSubstr("/soil/rho"));
  sph::io::FieldView null_data{"p", sph::io::FieldType::Float64, nullptr, 3, 1, false};
  EXPECT_THAT(error_of([&] { sph::io::write_snapshot(file, 0, 0, {{"soil", {null_data}}}); }), HasSubstr("no data"));
  EXPECT_FALSE(fs::exists(file));
}

sph::io::CheckpointHeader test_header() {
  sph::io::CheckpointHeader h;
  h.time = 0.1 + 0.2;
  h.step = 123456789012;
  h.reals = {{"dt", 1.0 / 3.0},
             {"tiny", std::numeric_limits<double>::denorm_min()},
             {"minus_zero", -0.0},
             {"nan", std::numeric_limits<double>::quiet_NaN()}};
  h.integers = {{"min", std::numeric_limits<std::int64_t>::min()},
                {"max", std::numeric_limits<std::int64_t>::max()},
                {"outputs", 7}};
  h.strings = {{"case_file", "[soil]\nE = 1.0e7  # Pa\nname = \"σ_zz test\"\n"}, {"empty", ""}};
  return h;
}

void expect_same_header(const sph::io::CheckpointHeader& a, const sph::io::CheckpointHeader& b) {
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
  EXPECT_EQ(a.step, b.step);
  ASSERT_EQ(a.reals.size(), b.reals.size());
  for (const auto& [k, v] : a.reals) {
    ASSERT_TRUE(b.reals.count(k)) << k;
    EXPECT_EQ(std::memcmp(&v, &b.reals.at(k), sizeof(double)), 0) << k;
  }
  EXPECT_EQ(a.integers, b.integers);
  EXPECT_EQ(a.strings, b.strings);
}

TEST_F(Hdf5Io, CheckpointRoundTripIsBitExact) {
  const TestSet<2> soil(50, 5), walls(0, 6);
  const auto header = test_header();
  const fs::path file = dir_ / "ck.h5";
  sph::io::write_checkpoint(file, header, {soil.block("soil"), walls.block("walls")});
  const auto ck = sph::io::read_checkpoint(file);
  expect_same_header(header, ck);
  ASSERT_EQ(ck.blocks.size(), 2u);
  TestSet<2> back(ck.block("soil").count, 77), back_walls(ck.block("walls").count, 78);
  sph::io::restore(ck.blocks, back.mutable_block("soil"));
  sph::io::restore(ck.blocks, back_walls.mutable_block("walls"));
  expect_same(soil, back);
  expect_same(walls, back_walls);

  // Writing the checkpoint that was read gives the same checkpoint again.
  sph::io::write_checkpoint(dir_ / "ck2.h5", ck);
  const auto again = sph::io::read_checkpoint(dir_ / "ck2.h5");
  expect_same_header(ck, again);
  TestSet<2> back2(again.block("soil").count, 79);
  sph::io::restore(again.blocks, back2.mutable_block("soil"));
  expect_same(soil, back2);
}

TEST_F(Hdf5Io, ParticleSetRestartIsBitIdentical) {
  sph::ParticleSet<2> soil("soil");
  for (int i = 0; i < 20; ++i) soil.add(sph::Vec<2>(0.1 * i, 1.0 / (i + 1)), 0.7 + i, 1800.0 + std::sqrt(i));
  for (auto& s : soil.stress) s << 1.0 / 3.0, 2, 3, 4, 5.0 / 7.0, 6, 7, 8, 9;  // not symmetric
  const auto blocks = [](auto& p) {
    using sph::io::mutable_view;
    return sph::io::MutableParticleBlock{p.name(),
                                         {mutable_view("x", p.x), mutable_view("v", p.v), mutable_view("mass", p.mass),
                                          mutable_view("rho", p.rho), mutable_view("stress", p.stress)}};
  };
  sph::io::CheckpointHeader header;
  header.reals["dt"] = 1e-5 / 3.0;
  sph::io::write_checkpoint(dir_ / "ck.h5", header, {sph::io::as_const(blocks(soil))});

  const auto ck = sph::io::read_checkpoint(dir_ / "ck.h5");
  sph::ParticleSet<2> back("soil");
  back.resize(static_cast<sph::Index>(ck.block("soil").count));
  sph::io::restore(ck.blocks, blocks(back));
  EXPECT_TRUE(same_bits(soil.x, back.x));
  EXPECT_TRUE(same_bits(soil.mass, back.mass));
  EXPECT_TRUE(same_bits(soil.rho, back.rho));
  EXPECT_TRUE(same_bits(soil.stress, back.stress));
  EXPECT_EQ(ck.reals.at("dt"), header.reals.at("dt"));
}

TEST_F(Hdf5Io, CheckpointWriteIsAtomic) {
  const TestSet<3> soil(8, 2);
  const fs::path file = dir_ / "ck.h5";
  sph::io::write_checkpoint(file, test_header(), {soil.block("soil")});
  const std::string good = file_bytes(file);
  auto header = test_header();
  header.reals["bad/name"] = 1.0;  // rejected after the particle sets were written
  EXPECT_THAT(error_of([&] { sph::io::write_checkpoint(file, header, {soil.block("soil")}); }), HasSubstr("bad/name"));
  EXPECT_EQ(file_bytes(file), good);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

TEST_F(Hdf5Io, RestoreChecksNamesAndShapes) {
  const TestSet<2> soil(4, 3);
  sph::io::write_checkpoint(dir_ / "ck.h5", {}, {soil.block("soil")});
  const auto ck = sph::io::read_checkpoint(dir_ / "ck.h5");
  TestSet<2> wrong(5, 0);
  EXPECT_THAT(error_of([&] { sph::io::restore(ck.blocks, wrong.mutable_block("soil")); }), HasSubstr("'x'"));
  TestSet<3> wrong_dim(4, 0);
  EXPECT_THAT(error_of([&] { sph::io::restore(ck.blocks, wrong_dim.mutable_block("soil")); }), HasSubstr("shape"));
  TestSet<2> right(4, 0);
  EXPECT_THAT(error_of([&] { sph::io::restore(ck.blocks, right.mutable_block("water")); }), HasSubstr("'water'"));
  std::vector<double> p(4);
  EXPECT_THAT(error_of([&] {
                sph::io::restore(ck.blocks, {"soil", {sph::io::mutable_view("p", p)}});
              }),
              HasSubstr("no stored field 'p'"));
  std::vector<std::int32_t> rho_as_int(4);
  EXPECT_THAT(error_of([&] {
                sph::io::restore(ck.blocks, {"soil", {sph::io::mutable_view("rho", rho_as_int)}});
              }),
              HasSubstr("float64"));
}

TEST_F(Hdf5Io, ReadErrorsNameTheFile) {
  const fs::path missing = dir_ / "missing.h5";
  EXPECT_THAT(error_of([&] { sph::io::read_checkpoint(missing); }), HasSubstr(missing.string()));
  EXPECT_THAT(error_of([&] { sph::io::read_snapshot(missing); }), HasSubstr("does not exist"));
  const fs::path text = dir_ / "text.h5";
  std::ofstream(text) << "not hdf5\n";
  EXPECT_THAT(error_of([&] { sph::io::read_checkpoint(text); }), HasSubstr(text.string()));
  sph::io::write_snapshot(dir_ / "snap.h5", 0, 0, {});
  EXPECT_THAT(error_of([&] { sph::io::read_checkpoint(dir_ / "snap.h5"); }), HasSubstr("sph-geo snapshot"));
}

TEST_F(Hdf5Io, ReadErrorsNameTheDataset) {
  if (!have_h5py()) GTEST_SKIP() << "/usr/bin/python3 with h5py is needed to damage a file";
  // One damaged copy of a good checkpoint per case, all damaged by one python run, and the message each gives.
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"del f['particles/soil/stress']", {"'/particles/soil/stress'", "dataset is missing"}},
      {"del f['particles/soil/rho']; f['particles/soil/rho'] = numpy.zeros((5,))",
       {"'/particles/soil/rho'", "shape [5], expected [6]"}},
      {"del f['particles/soil/id']; f['particles/soil/id'] = numpy.zeros((6,), dtype='int16')",
       {"'/particles/soil/id'", "neither float64 nor int32"}},
      {"del f['particles/soil']", {"'/particles/soil': group is missing"}},
      {"del f['reals']", {"'/reals': group is missing"}},
      {"del f.attrs['step']", {"attribute 'step' is missing"}},
  };
  const TestSet<2> soil(6, 4);
  std::string script = "import h5py, numpy\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = dir_ / ("ck" + std::to_string(i) + ".h5");
    sph::io::write_checkpoint(file, test_header(), {soil.block("soil")});
    script += "f = h5py.File('" + file.string() + "', 'r+'); " + cases[i].first + "; f.close()\n";
  }
  std::ofstream(dir_ / "damage.py") << script;
  ASSERT_EQ(std::system(("/usr/bin/python3 " + (dir_ / "damage.py").string()).c_str()), 0) << script;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = dir_ / ("ck" + std::to_string(i) + ".h5");
    const std::string msg = error_of([&] { sph::io::read_checkpoint(file); });
    EXPECT_THAT(msg, HasSubstr(file.string())) << cases[i].first;
    for (const auto& part : cases[i].second) EXPECT_THAT(msg, HasSubstr(part)) << cases[i].first;
  }
}

}  // namespace
