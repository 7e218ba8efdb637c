// `sph run` end to end: snapshots with an XDMF index, a CSV series, checkpoints, and a restart that
// reproduces the uninterrupted run's series to the last bit; and a periodic channel.
#include <sph/io/csv_series.hpp>
#include <sph/io/hdf5_io.hpp>
#include <sph/io/run_case.hpp>
#include <sph/io/scene.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

const char* kCase = R"(case = "tiny_dam_break"
dimension = 2
gravity = [0.0, -9.81]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [-0.05, -0.05]
hi = [0.45, 0.40]
periodic = [false, false]
[time]
dt = 1e-4
adaptive = false
end = 0.02
cfl = 0.25
viscous = 0.125
body_force = 0.25
[output]
snapshot_every = 0.005
checkpoint_every = 0.01
series_every = 0.001
[[fluid]]
name = "water"
rho0 = 1000.0
c0 = 20.0
eos = "tait"
nu = 1e-6
alpha = 0.05
beta = 0.0
xsph = 0.0
[[fluid.block]]
box = [0.0, 0.0, 0.1, 0.2]
[[boundary]]
name = "tank"
condition = "free_slip"
velocity = [0.0, 0.0]
record_force = true
[[boundary.wall]]
box = [0.0, 0.0, 0.4, 0.0]
pad = [3, 3, 3, 0]
normal = [0.0, 1.0]
[[boundary.wall]]
box = [0.0, 0.0, 0.0, 0.3]
pad = [3, 0, 0, 0]
normal = [1.0, 0.0]
[tiers.quick]
dx = 0.01
[tiers.full]
dx = 0.005
)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / name) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST(RunCase, WritesSnapshotsXdmfSeriesAndRestartsBitIdentically) {
  TempDir dir("sph_test_run_case");
  const auto file = dir.path / "case.toml";
  std::ofstream(file) << kCase;

  sph::io::RunOptions opt;
  opt.tier = "quick";
  opt.quiet = true;
  opt.out_dir = dir.path / "straight";
  EXPECT_EQ(sph::io::run_case(file, opt), 200);
  EXPECT_TRUE(fs::exists(opt.out_dir / "snapshots.xdmf"));
  EXPECT_TRUE(fs::exists(opt.out_dir / "checkpoint.h5"));
  const auto snap = sph::io::read_snapshot(opt.out_dir / "snapshots" / "step_000000050.h5");
  EXPECT_NEAR(snap.time, 0.005, 1e-12);
  EXPECT_EQ(snap.block("water").count, 200u);
  if (fs::exists("/usr/bin/python3")) {
    const std::string cmd = "/usr/bin/python3 " + std::string(SPH_SOURCE_DIR) + "/scripts/check_xdmf.py " +
                            (opt.out_dir / "snapshots.xdmf").string() + " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "check_xdmf.py rejected the series";
  }

  // Stop at t = 0.01 (a checkpoint is written at the end), then continue to the end from it.
  opt.out_dir = dir.path / "restarted";
  opt.end_time = 0.01;
  sph::io::run_case(file, opt);
  opt.end_time.reset();
  opt.restart = opt.out_dir / "checkpoint.h5";
  EXPECT_EQ(sph::io::run_case(file, opt), 200);
  EXPECT_EQ(slurp(dir.path / "straight" / "series.csv"), slurp(dir.path / "restarted" / "series.csv"));
  const auto a = sph::io::read_snapshot(dir.path / "straight" / "snapshots" / "step_000000200.h5");
  const auto b = sph::io::read_snapshot(dir.path / "restarted" / "snapshots" / "step_000000200.h5");
  EXPECT_EQ(a.block("water").field("x").f64, b.block("water").field("x").f64);
  EXPECT_EQ(a.block("water").field("rho").f64, b.block("water").field("rho").f64);
}

TEST(RunCase, UnknownKeyInACaseFileIsAnError) {
  TempDir dir("sph_test_run_case_bad");
  const auto file = dir.path / "case.toml";
  std::string text = kCase;
  text.replace(text.find("xsph = 0.0"), 10, "xsph = 0.0\nsmoothing = 2");
  std::ofstream(file) << text;
  sph::io::RunOptions opt;
  opt.tier = "quick";
  opt.quiet = true;
  opt.out_dir = dir.path / "out";
  try {
    sph::io::run_case(file, opt);
    FAIL() << "an unknown key was accepted";
  } catch (const sph::io::CaseFileError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("fluid[0].smoothing"));
    EXPECT_THAT(e.what(), testing::HasSubstr("case.toml"));
  }
}

// Every case file of the verification suite runs with `sph run`: a tier's keys other than dx belong to the harness.
TEST(RunCase, VerificationCaseFilesRun) {
  for (const char* name : {"column_collapse", "falling_head", "bearing_capacity_clay", "simple_shear", "dam_break",
                           "sheet_pile_seepage"}) {
    TempDir dir(std::string("sph_test_run_case_") + name);
    const fs::path file = fs::path(SPH_SOURCE_DIR) / "verification" / "cases" / name / "case.toml";
    sph::io::RunOptions opt;
    opt.tier = "quick";
    opt.quiet = true;
    opt.out_dir = dir.path / "out";
    opt.end_time = 0.0;  // set up only (and write the outputs at t = 0)
    EXPECT_NO_THROW(sph::io::run_case(file, opt)) << name;
  }
}

// Water moving uniformly through a periodic channel stays uniform: the periodic images make every particle
// see a full, symmetric neighbourhood (Galilean invariance of the scheme).
TEST(Simulation, PeriodicChannelKeepsUniformFlow) {
  const std::string text = R"(
dimension = 2
gravity = [0.0, 0.0]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [0.0, 0.0]
hi = [0.2, 0.1]
periodic = [true, true]
[time]
dt = 1e-4
adaptive = false
end = 1.0
cfl = 0.25
viscous = 0.125
body_force = 0.25
[output]
snapshot_every = 0.0
checkpoint_every = 0.0
series_every = 0.0
[[fluid]]
name = "water"
rho0 = 1000.0
c0 = 20.0
eos = "tait"
nu = 1e-6
alpha = 0.1
beta = 0.0
xsph = 0.5
[[fluid.block]]
box = [0.0, 0.0, 0.2, 0.1]
)";
  auto config = sph::io::Config::parse(text, "periodic.toml");
  auto scene = sph::io::build_scene<2>(config, 0.01);
  auto& sim = *scene.sim;
  for (auto& v : sim.fluids()[0].particles.v) v = sph::Vec<2>(1.0, 0.5);
  sim.initialise();
  for (int k = 0; k < 200; ++k) sim.step();  // the flow crosses the periodic boundary
  for (const auto& v : sim.fluids()[0].particles.v) {
    EXPECT_NEAR(v[0], 1.0, 1e-9);
    EXPECT_NEAR(v[1], 0.5, 1e-9);
  }
  for (const auto& r : sim.fluids()[0].particles.rho) EXPECT_NEAR(r, 1000.0, 1e-9);
  const auto& x = sim.fluids()[0].particles.x;
  for (const auto& p : x) EXPECT_TRUE(sim.domain().contains(p));
}

}  // namespace
