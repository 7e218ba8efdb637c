#pragma once
/// Runs verification cases and assembles the report.
#include "report.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sph::verify {

struct VerifyOptions {
  std::string tier = "full";                       ///< quick | full
  std::vector<std::string> cases;                  ///< empty: every registered case
  std::optional<std::filesystem::path> case_file;  ///< run a user's variant of a case instead
  std::filesystem::path report_dir = "reports/latest";
  std::filesystem::path cases_dir;          ///< where <name>/case.toml live
  std::filesystem::path plots_dir;          ///< where <name>.py figure scripts live
  std::string python = "/usr/bin/python3";  ///< Debian's interpreter (has matplotlib)
  int threads = 0;                          ///< 0: OpenMP default
  /// Cases run at once, each on threads / jobs OpenMP threads (at least one). The numbers are the same for any
  /// jobs (a case's results do not depend on its thread count); each case's wall time is then measured beside
  /// the others.
  int jobs = 1;
  bool figures = true;
  bool quiet = false;
  bool setup_only = false;  ///< set each case up (reads and checks its whole case file) without running it
};

/// Run the selected cases; a case that throws is recorded with its error and one failed check.
Report run_verification(const VerifyOptions& opt);

/// The order in which `jobs` > 1 workers start the cases `names`: the cases without a time in `last` (wall seconds
/// of the previous report of the same tier) first, in their order, then the others longest first, so that a long
/// case does not start last and run alone at the end. The report keeps the order of `names` whatever this is.
std::vector<std::size_t> start_order(const std::vector<std::string>& names, const std::map<std::string, double>& last);

}  // namespace sph::verify
