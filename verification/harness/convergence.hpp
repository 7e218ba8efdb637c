#pragma once
/// Convergence measures for refinement studies.
#include <vector>

namespace sph::verify {

/// Least-squares line y = intercept + slope x (ordinary least squares; needs two distinct x).
struct Line {
  double intercept = 0.0;
  double slope = 0.0;
};
Line fit_line(const std::vector<double>& x, const std::vector<double>& y);

/// Observed order p from errors e_k at spacings dx_k: least-squares slope of log e against log dx.
/// Needs at least two levels with e > 0.
double observed_order(const std::vector<double>& dx, const std::vector<double>& err);

/// Three-level study of a scalar f on grids with constant refinement ratio r > 1, f1 on the finest.
struct GridConvergence {
  double order = 0.0;         ///< p = ln((f3 - f2)/(f2 - f1)) / ln r
  double extrapolated = 0.0;  ///< Richardson: f1 + (f1 - f2)/(r^p - 1)
  double gci_fine = 0.0;      ///< GCI_12 = Fs |(f1 - f2)/f1| / (r^p - 1), Fs = 1.25
  bool monotone = false;      ///< (f3 - f2) and (f2 - f1) have the same sign
};

/// Roache P.J. (1994), Perspective: a method for uniform reporting of grid refinement studies,
/// J. Fluids Eng. 116:405-413 (safety factor Fs = 1.25 for three-grid studies).
GridConvergence grid_convergence(double f_fine, double f_medium, double f_coarse, double ratio);

}  // namespace sph::verify
