#include "runner.hpp"

#include "case.hpp"
#include "gsl_errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph::verify {

namespace fs = std::filesystem;

namespace {

/// One line on stderr; whole lines, also when several cases run at once.
void say(const std::string& line) {
  static std::mutex m;
  const std::lock_guard lock(m);
  std::cerr << line << std::flush;
}

/// Progress on stderr, at most a few lines per second, so that long runs show they are alive.
Progress make_progress(const std::string& name, bool quiet) {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [name, quiet, last](double fraction, const std::string& message) {
    if (quiet) return;
    const auto now = std::chrono::steady_clock::now();
    if (fraction < 1.0 && now - *last < std::chrono::milliseconds(500)) return;
    *last = now;
    say(fmt::format("  [{}] {:5.1f}%  {}\n", name, 100.0 * fraction, message));
  };
}

/// The OpenMP threads of this thread's parallel regions (the default where OpenMP is off).
int current_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Draw the case's figures with its matplotlib script, if there is one; returns PNGs relative to report_dir.
std::vector<std::string> draw_figures(const VerifyOptions& opt, const std::string& name, const fs::path& out_dir,
                                      CheckList& checks) {
  std::vector<std::string> figs;
  const fs::path script = opt.plots_dir / (name + ".py");
  if (!opt.figures || !fs::exists(script)) return figs;
  if (!fs::exists(opt.python)) {
    checks.info("figures not drawn", 0.0, "", opt.python + " not found (scripts/setup installs python3-matplotlib)");
    return figs;
  }
  const std::string cmd = shell_quote(opt.python) + " " + shell_quote(script.string()) + " " +
                          shell_quote(out_dir.string()) + " > " + shell_quote((out_dir / "plot.log").string()) +
                          " 2>&1";
  if (std::system(cmd.c_str()) != 0)
    checks.info("figures not drawn", 0.0, "", "figure script failed; see " + (out_dir / "plot.log").string());
  std::vector<fs::path> pngs;
  for (const auto& e : fs::directory_iterator(out_dir))
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  std::sort(pngs.begin(), pngs.end());
  for (const auto& p : pngs) figs.push_back((fs::path(name) / p.filename()).string());
  return figs;
}

/// Records that a case could not set up, run or be reported: its error and one failed check.
void failed(CaseResult& res, CheckList& checks, const std::exception& e) {
  res.error = e.what();
  checks.add("case ran", 0.0, 1.0, 0.0, ToleranceKind::absolute, "", "the case must set up and run");
}

/// Sets up, runs and evaluates one case; every error is recorded in the result, none is thrown.
CaseResult run_one(const VerifyOptions& opt, const CaseInfo& info, const fs::path& case_file) {
  CaseResult res;
  res.name = info.name;
  res.summary = info.summary;
  res.case_file = case_file.string();
  CheckList checks(info.name);
  RunContext ctx;
  ctx.tier = opt.tier;
  ctx.out_dir = opt.report_dir / info.name;
  ctx.threads = opt.threads;
  ctx.progress = make_progress(info.name, opt.quiet);
  res.threads = current_threads();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    fs::remove_all(ctx.out_dir);
    fs::create_directories(ctx.out_dir);
    const auto config = io::Config::load(case_file);
    const auto declared = config.string("case");
    if (declared != info.name)
      config.fail("case", fmt::format("= \"{}\" but this file is run as case '{}'", declared, info.name));
    const auto tiers = config.table("tiers");
    const auto tier = tiers.table(opt.tier);
    auto c = info.make();
    c->setup(config, tier, ctx);
    // Every key must have been read, except the tiers that are not run now (validated when they are).
    for (const auto& t : {"quick", "full"})
      if (t != opt.tier && tiers.has(t)) tiers.table(t).mark_all_used();
    config.check_all_used();
    if (opt.setup_only)  // a status, not a check: a case file that fails to set up fails "case ran" below
      checks.info("case file set up", 1.0, "",
                  fmt::format("--setup-only: the {} tier's case file was read and checked, every key used; the case "
                              "was not run",
                              opt.tier));
    else {
      c->run(ctx);
      c->evaluate(checks);
    }
  } catch (const std::exception& e) {
    failed(res, checks, e);
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.error.empty() && !opt.setup_only) {
    try {
      res.figures = draw_figures(opt, info.name, ctx.out_dir, checks);
    } catch (const std::exception& e) {  // e.g. the case's folder gone: the case, not the whole run, fails
      failed(res, checks, e);
    }
  }
  res.checks = checks.checks();
  res.infos = checks.infos();
  return res;
}

/// Wall seconds per case of the report already in `dir` for `tier` (empty when there is none or it cannot be read).
std::map<std::string, double> last_wall_times(const fs::path& dir, const std::string& tier) {
  std::map<std::string, double> out;
  try {
    std::ifstream in(dir / "summary.json");
    if (!in) return out;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Report last = read_json(text);
    if (last.tier != tier) return out;
    for (const auto& c : last.cases)
      if (c.error.empty() && c.wall_seconds > 0.0) out[c.name] = c.wall_seconds * std::max(1, c.threads);
  } catch (const std::exception&) {
    out.clear();  // only a hint for the order: a missing or malformed old report changes nothing else
  }
  return out;
}

}  // namespace

std::vector<std::size_t> start_order(const std::vector<std::string>& names, const std::map<std::string, double>& last) {
  std::vector<std::size_t> order(names.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto time = [&](std::size_t k) {
    const auto it = last.find(names[k]);
    return it == last.end() || !(it->second >= 0.0) ? -1.0 : it->second;  // NaN: unknown
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double ta = time(a), tb = time(b);
    if ((ta < 0.0) != (tb < 0.0)) return ta < 0.0;  // unknown first
    return ta > tb;
  });
  return order;
}

Report run_verification(const VerifyOptions& opt) {
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#endif
  if (opt.tier != "quick" && opt.tier != "full")
    throw std::invalid_argument("unknown tier '" + opt.tier + "'; valid tiers: quick, full");
  if (opt.jobs < 1) throw std::invalid_argument(fmt::format("--jobs must be at least 1, got {}", opt.jobs));
  gsl_errors_as_status();  // once, before any worker starts (harness/gsl_errors.hpp)
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  Report report;
  report.tier = opt.tier;
  if (opt.case_file) {
    const auto config = io::Config::load(*opt.case_file);
    const auto& info = find_case(config.string("case"));
    report.cases.push_back(run_one(opt, info, *opt.case_file));
    report.wall_seconds = elapsed();
    return report;
  }
  std::vector<const CaseInfo*> selected;
  if (opt.cases.empty())
    for (const auto& c : registered_cases()) selected.push_back(&c);
  else
    for (const auto& n : opt.cases) {
      if (std::find(opt.cases.begin(), opt.cases.end(), n) !=
          opt.cases.begin() + static_cast<std::ptrdiff_t>(selected.size()))
        throw std::invalid_argument(fmt::format("--case {} is given twice", n));
      selected.push_back(&find_case(n));
    }
  report.cases.resize(selected.size());
  // `jobs` workers take the cases in order, each case on its share of the threads; the report keeps the order of
  // `selected` whatever order they finish in. A case's numbers do not depend on its thread count.
  const int jobs = std::min<int>(opt.jobs, std::max<int>(1, static_cast<int>(selected.size())));
  const int threads_each = std::max(1, (opt.threads > 0 ? opt.threads : current_threads()) / jobs);
  std::vector<std::string> names;
  for (const auto* info : selected) names.push_back(info->name);
  const auto order =
      start_order(names, jobs > 1 ? last_wall_times(opt.report_dir, opt.tier) : std::map<std::string, double>{});
  std::atomic<std::size_t> next{0};
  auto worker = [&](bool own_threads) {
#ifdef _OPENMP
    if (own_threads) omp_set_num_threads(threads_each);
#else
    (void)own_threads;
#endif
    for (std::size_t n; (n = next++) < selected.size();) {
      const std::size_t k = order[n];
      const auto* info = selected[k];
      if (!opt.quiet) say(fmt::format("case {} ({} tier)\n", info->name, opt.tier));
      report.cases[k] = run_one(opt, *info, opt.cases_dir / info->name / "case.toml");
    }
  };
#ifdef _OPENMP
  if (jobs > 1 && omp_get_proc_bind() != omp_proc_bind_false)
    say(
        fmt::format("warning: OpenMP thread binding is on (OMP_PROC_BIND / OMP_PLACES / GOMP_CPU_AFFINITY); the {} "
                    "cases run at once may then share one core: unset it for --jobs\n",
                    jobs));
#endif
  if (jobs == 1)
    worker(false);
  else {
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker, true);
    for (auto& t : pool) t.join();
  }
  report.jobs = jobs;
  report.wall_seconds = elapsed();
  return report;
}

}  // namespace sph::verify
