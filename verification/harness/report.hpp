#pragma once
/// The verification report: summary.md, summary.json, junit.xml and one Markdown page per case.
///
/// summary.json has the shape other tools read (extend it, never break it):
/// {"tier": "...", "cases": [{"name": "...", "wall_seconds": 1.0, "checks": [{"name": "...", "measured": 0.0,
///  "reference": 0.0, "tolerance": 0.0, "tolerance_kind": "relative|absolute", "unit": "...", "source": "...",
///  "passed": true}]}], "passed": 0, "failed": 0}
/// Extensions: each check also has "comparison" (within|at_least|at_most); each case has "summary",
/// "info" (rows without pass/fail), "figures" and "error" (set when the case could not run, which counts
/// as one failed check named "case ran"), and "threads" (its OpenMP threads); the top level has "jobs" (cases run
/// at once) and "wall_seconds" (the whole run).
#include "check.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sph::verify {

struct CaseResult {
  std::string name;
  std::string summary;
  std::string case_file;
  double wall_seconds = 0.0;
  std::vector<Check> checks;
  std::vector<Info> infos;
  std::vector<std::string> figures;  ///< PNG paths relative to the report folder
  std::string error;                 ///< non-empty when setup/run threw
  int threads = 0;                   ///< OpenMP threads the case ran on (0: not recorded)
};

struct Report {
  std::string tier;
  int jobs = 1;               ///< cases run at once
  double wall_seconds = 0.0;  ///< the whole run (0: not recorded)
  std::vector<CaseResult> cases;
  int passed() const;
  int failed() const;
};

std::string to_json(const Report& r);
std::string to_markdown(const Report& r);
std::string to_junit(const Report& r);
std::string case_page(const CaseResult& c);
/// A table for the terminal: one line per check.
std::string to_terminal(const Report& r);

/// Write summary.md, summary.json, junit.xml and <case>.md into `dir`.
void write_report(const Report& r, const std::filesystem::path& dir);

/// Parse summary.json back (for tests and tools); throws on a malformed file.
Report read_json(const std::string& text);

}  // namespace sph::verify
