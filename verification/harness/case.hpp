#pragma once
/// The lifecycle of a verification case: set up from a case file and a tier, run with progress, evaluate
/// into checks. A case never writes the report; it writes its own data (CSV) into `out_dir` for figures.
#include "check.hpp"

#include <sph/io/case_file.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sph::verify {

/// Progress sink: `fraction` in [0, 1], `message` says what is being done.
using Progress = std::function<void(double fraction, const std::string& message)>;

struct RunContext {
  std::string tier;               ///< "quick" or "full"
  std::filesystem::path out_dir;  ///< this case's folder in the report, for its data files
  int threads = 1;
  Progress progress = [](double, const std::string&) {};
};

class Case {
 public:
  virtual ~Case() = default;
  /// Read every parameter from `config` (the case file). `tier` is the table `tiers.<tier>` of that file,
  /// holding what differs between the quick and full tiers. Invalid input throws io::CaseFileError.
  virtual void setup(const io::Config& config, const io::Config& tier, const RunContext& ctx) = 0;
  virtual void run(const RunContext& ctx) = 0;
  virtual void evaluate(CheckList& checks) = 0;
};

struct CaseInfo {
  std::string name;
  std::string summary;  ///< one line: what it verifies
  std::function<std::unique_ptr<Case>()> make;
};

/// Every case, in report order. One explicit list: see verification/src/registry.cpp.
const std::vector<CaseInfo>& registered_cases();
/// Find a case by name; an unknown name is an error that lists the valid ones.
const CaseInfo& find_case(const std::string& name);

}  // namespace sph::verify
