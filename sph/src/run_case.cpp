#include <sph/io/csv_series.hpp>
#include <sph/io/hdf5_io.hpp>
#include <sph/io/particle_fields.hpp>
#include <sph/io/run_case.hpp>
#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

namespace sph::io {

namespace fs = std::filesystem;

namespace {

template <int Dim>
std::vector<MutableParticleBlock> all_state(Simulation<Dim>& sim) {
  std::vector<MutableParticleBlock> blocks;
  for (auto& f : sim.fluids()) blocks.push_back(state_fields(f.particles));
  for (auto& f : sim.soils()) blocks.push_back(state_fields(f.particles));
  for (auto& b : sim.boundaries()) blocks.push_back(state_fields(b.particles));
  return blocks;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

template <int Dim>
void save_checkpoint(const fs::path& path, Simulation<Dim>& sim, const std::string& case_text) {
  CheckpointHeader h;
  h.time = sim.time();
  h.step = sim.step_count();
  h.reals["dt"] = sim.dt();
  h.strings["case_file"] = case_text;
  std::vector<ParticleBlock> blocks;
  for (const auto& b : all_state(sim)) blocks.push_back(as_const(b));
  write_checkpoint(path, h, blocks);
}

template <int Dim>
void load_checkpoint(const fs::path& path, Simulation<Dim>& sim, const std::string& case_text) {
  const auto cp = read_checkpoint(path);
  const auto it = cp.strings.find("case_file");
  if (it == cp.strings.end() || it->second != case_text)
    throw IoError(fmt::format("{}: checkpoint was written for a different case file; restart needs the same file",
                              path.string()));
  for (const auto& b : all_state(sim)) {
    const auto& stored = cp.block(b.name);
    restore({stored}, b);
  }
  const auto dt = cp.reals.find("dt");
  if (dt == cp.reals.end()) throw IoError(fmt::format("{}: checkpoint has no dt", path.string()));
  sim.restore_clock(cp.time, cp.step, dt->second);
}

namespace {

template <int Dim>
std::int64_t run_dim(const fs::path& case_file, const RunOptions& opt) {
  const auto config = Config::load(case_file);
  const std::string case_text = read_text(case_file);
  // `case` names the verification case and [check] holds what only the harness reads; a run ignores both.
  (void)config.string_or("case", "");
  if (config.has("check")) config.table("check").mark_all_used();
  const auto tiers = config.table("tiers");
  const auto tier = tiers.table(opt.tier);
  const Real dx = tier.real("dx", Bounds::positive());
  // A tier's other keys (further resolutions, runs, end times) are the verification harness's, like [check]:
  // `sph run` uses the tier's dx only.
  tier.mark_all_used();
  for (const auto& t : {"quick", "full"})
    if (t != opt.tier && tiers.has(t)) tiers.table(t).mark_all_used();
  auto scene = build_scene<Dim>(config, dx);
  config.check_all_used();
  auto& sim = *scene.sim;
  sim.initialise();
  if (opt.restart) load_checkpoint(*opt.restart, sim, case_text);
  const Real end = opt.end_time.value_or(scene.output.end_time);

  fs::create_directories(opt.out_dir / "snapshots");
  std::vector<std::string> columns{"time", "step", "dt", "kinetic_energy", "elastic_energy", "potential_energy"};
  for (const auto& b : sim.boundaries())
    if (b.record_force)
      for (int d = 0; d < Dim; ++d) columns.push_back(fmt::format("force_{}_{}", b.particles.name(), "xyz"[d]));
  auto series = opt.restart ? CsvSeries::reopen(opt.out_dir / "series.csv", columns, sim.time())
                            : CsvSeries(opt.out_dir / "series.csv", columns);
  std::vector<SnapshotEntry> snapshots;
  if (opt.restart && fs::exists(opt.out_dir / "snapshots"))
    for (const auto& e : fs::directory_iterator(opt.out_dir / "snapshots"))
      if (e.path().extension() == ".h5") {
        auto entry = read_snapshot_entry(e.path());
        if (entry.time <= sim.time() + 1e-12) snapshots.push_back(std::move(entry));
      }
  std::sort(snapshots.begin(), snapshots.end(), [](const auto& a, const auto& b) { return a.step < b.step; });

  std::vector<Observer<Dim>> obs;
  obs.push_back({scene.output.series_every, [&](const Simulation<Dim>& s) {
                   std::vector<double> row{s.time(),
                                           static_cast<double>(s.step_count()),
                                           s.dt(),
                                           s.kinetic_energy(),
                                           s.elastic_energy(),
                                           s.potential_energy()};
                   for (const auto& b : s.boundaries())
                     if (b.record_force)
                       for (int d = 0; d < Dim; ++d) row.push_back(b.force[d]);
                   series.append(row);
                 }});
  if (scene.output.snapshot_every > 0.0)
    obs.push_back({scene.output.snapshot_every, [&](const Simulation<Dim>& s) {
                     std::vector<std::vector<std::int32_t>> ids;
                     std::vector<ParticleBlock> blocks;
                     std::int32_t k = 0;
                     for (const auto& f : s.fluids()) ids.emplace_back(f.particles.x.size(), k++);
                     for (const auto& f : s.soils()) ids.emplace_back(f.particles.x.size(), k++);
                     for (const auto& b : s.boundaries()) ids.emplace_back(b.particles.x.size(), k++);
                     k = 0;
                     for (const auto& f : s.fluids()) blocks.push_back(snapshot_fields(f.particles, ids[k++]));
                     for (const auto& f : s.soils()) blocks.push_back(snapshot_fields(f.particles, ids[k++]));
                     for (const auto& b : s.boundaries()) blocks.push_back(snapshot_fields(b.particles, ids[k++]));
                     const auto file = opt.out_dir / "snapshots" / fmt::format("step_{:09d}.h5", s.step_count());
                     snapshots.push_back(write_snapshot(file, s.time(), s.step_count(), blocks));
                     write_xdmf(opt.out_dir / "snapshots.xdmf", snapshots, Dim);
                   }});
  if (scene.output.checkpoint_every > 0.0)
    obs.push_back({scene.output.checkpoint_every, [&](const Simulation<Dim>& s) {
                     (void)s;
                     save_checkpoint(opt.out_dir / "checkpoint.h5", sim, case_text);
                   }});
  auto progress = [&](const ProgressInfo& p) {
    if (opt.quiet) return;
    std::cerr << fmt::format("t = {:.5g} / {:.5g} s  step {}  {:.0f} steps/s  ETA {:.0f} s\n", p.time, p.end_time,
                             p.step, p.steps_per_second, p.eta_seconds);
  };
  try {
    run_until<Dim>(sim, end, obs, progress, /*at_start=*/!opt.restart);
  } catch (const SimulationError& e) {
    sim.restore_last_good();
    const auto cp = opt.out_dir / "checkpoint_failure.h5";
    save_checkpoint(cp, sim, case_text);
    throw SimulationError(
        fmt::format("{} (last good state, step {}, written to {})", e.what(), sim.step_count(), cp.string()));
  }
  if (scene.output.checkpoint_every > 0.0) save_checkpoint(opt.out_dir / "checkpoint.h5", sim, case_text);
  return sim.step_count();
}

}  // namespace

std::int64_t run_case(const fs::path& case_file, const RunOptions& opt) {
  const auto config = Config::load(case_file);
  return scene_dimension(config) == 2 ? run_dim<2>(case_file, opt) : run_dim<3>(case_file, opt);
}

template void save_checkpoint<2>(const fs::path&, Simulation<2>&, const std::string&);
template void save_checkpoint<3>(const fs::path&, Simulation<3>&, const std::string&);
template void load_checkpoint<2>(const fs::path&, Simulation<2>&, const std::string&);
template void load_checkpoint<3>(const fs::path&, Simulation<3>&, const std::string&);

}  // namespace sph::io
