/// The `sph` command-line program.
///   sph verify [--tier quick|full] [--case NAME]... [--case-file FILE.toml] [--report DIR] [--threads N]
///   sph list
#include "case.hpp"
#include "runner.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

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
  verify->add_option("--cases-dir", vopt.cases_dir, "folder of <case>/case.toml");
  verify->add_flag("--no-figures", [&](std::int64_t) { vopt.figures = false; }, "do not draw figures");
  verify->add_flag("--quiet", vopt.quiet, "no progress lines");

  auto* list = app.add_subcommand("list", "list the verification cases");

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
    if (*verify) {
      if (!case_file.empty()) vopt.case_file = case_file;
      const auto report = sph::verify::run_verification(vopt);
      sph::verify::write_report(report, vopt.report_dir);
      std::cout << sph::verify::to_terminal(report);
      std::cout << fmt::format("report: {}\n", (vopt.report_dir / "summary.md").string());
      return report.failed() == 0 ? 0 : 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "sph: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
