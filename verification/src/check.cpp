#include "check.hpp"

#include <cmath>

namespace sph::verify {

const char* to_string(ToleranceKind k) { return k == ToleranceKind::relative ? "relative" : "absolute"; }

const char* to_string(Comparison c) {
  switch (c) {
    case Comparison::within: return "within";
    case Comparison::at_least: return "at_least";
    case Comparison::at_most: return "at_most";
  }
  return "within";
}

bool passes(double measured, double reference, double tolerance, ToleranceKind kind, Comparison cmp) {
  if (!std::isfinite(measured)) return false;
  const double tol = kind == ToleranceKind::relative ? tolerance * std::abs(reference) : tolerance;
  switch (cmp) {
    case Comparison::within: return std::abs(measured - reference) <= tol;
    case Comparison::at_least: return measured >= reference - tol;
    case Comparison::at_most: return measured <= reference + tol;
  }
  return false;
}

Check& CheckList::add(std::string name, double measured, double reference, double tolerance, ToleranceKind kind,
                      std::string unit, std::string source, Comparison cmp) {
  Check c;
  c.case_name = case_name_;
  c.name = std::move(name);
  c.measured = measured;
  c.reference = reference;
  c.tolerance = tolerance;
  c.tolerance_kind = kind;
  c.comparison = cmp;
  c.unit = std::move(unit);
  c.source = std::move(source);
  c.passed = passes(measured, reference, tolerance, kind, cmp);
  checks_.push_back(std::move(c));
  return checks_.back();
}

}  // namespace sph::verify
