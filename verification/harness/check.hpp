#pragma once
/// A verification check: one number computed by the solver in this run against a reference value from a
/// cited source, with a stated tolerance.
///
/// Pass rule, with tol_abs = tolerance (absolute) or tolerance * |reference| (relative):
///   within:   |measured - reference| <= tol_abs
///   at_least: measured >= reference - tol_abs      (e.g. an observed order of at least 2 - 0.2)
///   at_most:  measured <= reference + tol_abs      (e.g. an error norm below a bound)
/// A non-finite measured value always fails.
#include <string>
#include <vector>

namespace sph::verify {

enum class ToleranceKind { relative, absolute };
enum class Comparison { within, at_least, at_most };

const char* to_string(ToleranceKind k);
const char* to_string(Comparison c);

struct Check {
  std::string case_name;
  std::string name;
  double measured = 0.0;
  double reference = 0.0;
  double tolerance = 0.0;
  ToleranceKind tolerance_kind = ToleranceKind::absolute;
  Comparison comparison = Comparison::within;
  std::string unit;
  std::string source;
  bool passed = false;
};

/// A number shown in the report without pass/fail (e.g. what the paper's misprinted kernel integrates to).
struct Info {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string note;
};

/// Evaluate the pass rule.
bool passes(double measured, double reference, double tolerance, ToleranceKind kind, Comparison cmp);

/// Collects the checks and information rows of one case; sets case_name and passed on each.
class CheckList {
 public:
  explicit CheckList(std::string case_name) : case_name_(std::move(case_name)) {}

  Check& add(std::string name, double measured, double reference, double tolerance, ToleranceKind kind,
             std::string unit, std::string source, Comparison cmp = Comparison::within);
  Check& relative(std::string name, double measured, double reference, double tolerance, std::string unit,
                  std::string source) {
    return add(std::move(name), measured, reference, tolerance, ToleranceKind::relative, std::move(unit),
               std::move(source));
  }
  Check& absolute(std::string name, double measured, double reference, double tolerance, std::string unit,
                  std::string source) {
    return add(std::move(name), measured, reference, tolerance, ToleranceKind::absolute, std::move(unit),
               std::move(source));
  }
  /// measured >= reference - tolerance (absolute)
  Check& at_least(std::string name, double measured, double reference, double tolerance, std::string unit,
                  std::string source) {
    return add(std::move(name), measured, reference, tolerance, ToleranceKind::absolute, std::move(unit),
               std::move(source), Comparison::at_least);
  }
  /// measured <= reference + tolerance (absolute); use reference 0 for "below tolerance"
  Check& at_most(std::string name, double measured, double reference, double tolerance, std::string unit,
                 std::string source) {
    return add(std::move(name), measured, reference, tolerance, ToleranceKind::absolute, std::move(unit),
               std::move(source), Comparison::at_most);
  }
  void info(std::string name, double value, std::string unit, std::string note) {
    infos_.push_back({std::move(name), value, std::move(unit), std::move(note)});
  }

  const std::vector<Check>& checks() const { return checks_; }
  const std::vector<Info>& infos() const { return infos_; }
  std::vector<Check>& checks() { return checks_; }

 private:
  std::string case_name_;
  std::vector<Check> checks_;
  std::vector<Info> infos_;
};

}  // namespace sph::verify
