/// The `sph` command-line program.
///   sph verify [--tier quick|full] [--case NAME]... [--case-file FILE.toml] [--report DIR] [--threads N] [--jobs N]
///   sph run CASE.toml [--out DIR] [--threads N] [--restart CHECKPOINT] [--tier quick|full] [--end T]
///   sph list
///   sph point MATERIAL.toml [--out FILE.csv]
#include "case.hpp"
#include "runner.hpp"

#include <sph/io/run_case.hpp>
#include <sph/materials/material_point.hpp>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <iostream>

#ifdef _OPENMP
#include <omp.h>
#endif

int main(int argc, char** argv) {
  CLI::App app{"sph-geo: SPH for large-deformation geotechnics, with its verification suite"};
  app.require_subcommand(1);

  sph::verify::VerifyOptions vopt;
  vopt.cases_dir = std::filesystem::path(SPH_SOURCE_DIR) / "verification" / "cases";
  vopt.plots_dir = std::filesystem::path(SPH_SOURCE_DIR) / "verification" / "plots";
  std::string case_file;
  auto* verify = app.add_subcommand("verify", "run verification cases and write the report");
  verify->add_option("--tier", vopt.tier, "quick (CI) or full (paper resolution)")
      ->check(CLI::IsMember({"quick", "full"}));
  verify->add_option("--case", vopt.cases, "run only these cases (repeatable)");
  verify->add_option("--case-file", case_file, "run a variant of a case from this file")->check(CLI::ExistingFile);
  verify->add_option("--report", vopt.report_dir, "report folder");
  verify->add_option("--threads", vopt.threads, "OpenMP threads (0: default)")->check(CLI::NonNegativeNumber);
  verify
      ->add_option("--jobs", vopt.jobs,
                   "cases run at once, each on threads / jobs OpenMP threads (default 1; the numbers do not change)")
      ->check(CLI::PositiveNumber);
  verify->add_option("--cases-dir", vopt.cases_dir, "folder of <case>/case.toml");
  verify->add_flag(
      "--no-figures", [&](std::int64_t) { vopt.figures = false; }, "do not draw figures");
  verify->add_flag("--quiet", vopt.quiet, "no progress lines");
  verify->add_flag("--setup-only", vopt.setup_only,
                   "set each case up without running it: reads and checks the tier's case files (bad keys, values, "
                   "geometry) in seconds");
  bool runs_only = false;
  verify->add_flag("--runs-only", runs_only,
                   "exit 0 when every case ran, even if checks failed (CTest's smoke run of the quick tier; "
                   "`make verify` is the pass/fail gate)");

  auto* list = app.add_subcommand("list", "list the verification cases");

  sph::io::RunOptions ropt;
  std::string run_file, restart_file;
  int run_threads = 0;
  double end_time = -1.0;
  auto* run = app.add_subcommand("run", "run a case file: snapshots (HDF5 + XDMF), CSV series, checkpoints");
  run->add_option("case_file", run_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", ropt.out_dir, "output folder");
  run->add_option("--threads", run_threads, "OpenMP threads (0: default)")->check(CLI::NonNegativeNumber);
  run->add_option("--restart", restart_file, "continue from this checkpoint")->check(CLI::ExistingFile);
  run->add_option("--tier", ropt.tier, "which [tiers.*] table gives dx")->check(CLI::IsMember({"quick", "full"}));
  run->add_option("--end", end_time, "stop at this time instead of [time] end [s]");
  run->add_flag("--quiet", ropt.quiet, "no progress lines");

  std::string point_file, point_out;
  auto* point = app.add_subcommand("point", "material-point test: integrate a material along a strain path, write CSV");
  point->add_option("material_file", point_file, "material and path (TOML)")->required()->check(CLI::ExistingFile);
  point->add_option("--out", point_out, "CSV file (default: <material file stem>.csv here)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*list) {
      for (const auto& c : sph::verify::registered_cases()) std::cout << fmt::format("{:<28} {}\n", c.name, c.summary);
      return 0;
    }
    if (*run) {
#ifdef _OPENMP
      if (run_threads > 0) omp_set_num_threads(run_threads);
#endif
      if (!restart_file.empty()) ropt.restart = restart_file;
      if (end_time > 0.0) ropt.end_time = end_time;
      const auto steps = sph::io::run_case(run_file, ropt);
      std::cout << fmt::format("done: {} steps; output in {}\n", steps, ropt.out_dir.string());
      return 0;
    }
    if (*point) {
      const auto setup = sph::load_material_point(point_file);
      const auto rows = sph::run_material_point(setup.material, setup.path);
      if (point_out.empty()) point_out = std::filesystem::path(point_file).stem().string() + ".csv";
      const std::string material = sph::describe(setup.material), path = sph::describe(setup.path);
      sph::write_material_point_csv(point_out, rows,
                                    {"sph point " + point_file, "material: " + material, "path: " + path});
      const auto& last = rows.back();
      std::cout << fmt::format("material: {}\npath: {}\n", material, path);
      std::cout << fmt::format(
          "final: sxy = {:.6g} Pa, syy = {:.6g} Pa, p = {:.6g} Pa, sqrt(J2) = {:.6g} Pa, f = {:.3g} Pa, "
          "yielded = {}\n",
          last.stress(0, 1), last.stress(1, 1), last.p, last.sqrt_j2, last.f, last.yielded);
      std::cout << fmt::format("done: {} steps; {} rows in {}\n", setup.path.steps, rows.size(), point_out);
      return 0;
    }
    if (*verify) {
      if (!case_file.empty()) vopt.case_file = case_file;
      const auto report = sph::verify::run_verification(vopt);
      sph::verify::write_report(report, vopt.report_dir);
      std::cout << sph::verify::to_terminal(report);
      std::cout << fmt::format("report: {}\n", (vopt.report_dir / "summary.md").string());
      bool all_ran = true;
      for (const auto& c : report.cases) all_ran = all_ran && c.error.empty();
      if (runs_only) {
        if (report.failed() > 0)
          std::cout << fmt::format("note: {} check(s) failed; see the report (pass/fail gate: make verify)\n",
                                   report.failed());
        return all_ran ? 0 : 1;
      }
      return report.failed() == 0 ? 0 : 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "sph: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
