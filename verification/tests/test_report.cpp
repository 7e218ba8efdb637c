// The verification report: summary.json contract, counts, round trip, JUnit and Markdown, and the pass rule.
#include "case.hpp"
#include "check.hpp"
#include "report.hpp"
#include "runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using nlohmann::json;
using sph::verify::CaseResult;
using sph::verify::Check;
using sph::verify::CheckList;
using sph::verify::Comparison;
using sph::verify::passes;
using sph::verify::Report;
using sph::verify::ToleranceKind;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

/// Two cases: 'alpha' with 3 passing and 1 failing check (plus an info row), 'beta' with 1 passing and a
/// NaN-measured (failing) check. 4 passed, 2 failed in all.
Report sample_report() {
  Report r;
  r.tier = "quick";
  {
    CheckList cl("alpha");
    cl.relative("kernel integral", 1.0 + 1e-9, 1.0, 1e-6, "-", "Monaghan & Lattanzio (1985)");
    cl.absolute("zero gradient", 3e-13, 0.0, 1e-12, "1/m", "symmetry");
    cl.at_least("observed order", 1.95, 2.0, 0.2, "-", "Quinlan et al. (2006)");
    cl.at_most("L2 error", 0.5, 0.1, 0.01, "m", "bound chosen for this test");  // fails
    cl.info("paper Eq. 4 integral", 2.79, "-", "misprint");
    CaseResult c;
    c.name = "alpha";
    c.summary = "first case";
    c.case_file = "verification/cases/alpha/case.toml";
    c.wall_seconds = 1.25;
    c.checks = cl.checks();
    c.infos = cl.infos();
    c.figures = {"alpha/fig.png"};
    r.cases.push_back(c);
  }
  {
    CheckList cl("beta");
    cl.absolute("pressure at base", 9810.0, 9806.65, 5.0, "Pa", "hydrostatics");
    cl.relative("settlement", kNaN, 0.01, 0.05, "m", "Terzaghi (1943)");  // fails: not finite
    CaseResult c;
    c.name = "beta";
    c.summary = "second case";
    c.wall_seconds = 0.5;
    c.checks = cl.checks();
    r.cases.push_back(c);
  }
  return r;
}

TEST(ReportJson, HasTheContractShape) {
  const Report r = sample_report();
  const json j = json::parse(sph::verify::to_json(r));
  ASSERT_TRUE(j.is_object());
  for (const char* k : {"tier", "cases", "passed", "failed"}) ASSERT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["tier"].is_string());
  EXPECT_EQ(j["tier"], "quick");
  ASSERT_TRUE(j["cases"].is_array());
  EXPECT_TRUE(j["passed"].is_number_integer());
  EXPECT_TRUE(j["failed"].is_number_integer());
  EXPECT_EQ(j["passed"].get<int>(), 4);
  EXPECT_EQ(j["failed"].get<int>(), 2);
  ASSERT_EQ(j["cases"].size(), 2u);
  std::size_t n_checks = 0;
  for (std::size_t ci = 0; ci < j["cases"].size(); ++ci) {
    const auto& jc = j["cases"][ci];
    ASSERT_TRUE(jc.is_object());
    for (const char* k : {"name", "wall_seconds", "checks"}) ASSERT_TRUE(jc.contains(k)) << k;
    EXPECT_TRUE(jc["name"].is_string());
    EXPECT_EQ(jc["name"], r.cases[ci].name);
    EXPECT_TRUE(jc["wall_seconds"].is_number());
    EXPECT_DOUBLE_EQ(jc["wall_seconds"].get<double>(), r.cases[ci].wall_seconds);
    ASSERT_TRUE(jc["checks"].is_array());
    ASSERT_EQ(jc["checks"].size(), r.cases[ci].checks.size());
    for (std::size_t k = 0; k < jc["checks"].size(); ++k) {
      const auto& jk = jc["checks"][k];
      const Check& c = r.cases[ci].checks[k];
      ASSERT_TRUE(jk.is_object());
      for (const char* key :
           {"name", "measured", "reference", "tolerance", "tolerance_kind", "unit", "source", "passed"})
        ASSERT_TRUE(jk.contains(key)) << key;
      EXPECT_TRUE(jk["name"].is_string());
      EXPECT_EQ(jk["name"], c.name);
      for (const char* key : {"measured", "reference", "tolerance"})
        EXPECT_TRUE(jk[key].is_number() || jk[key].is_null()) << key;
      EXPECT_TRUE(jk["tolerance_kind"].is_string());
      EXPECT_THAT(jk["tolerance_kind"].get<std::string>(), ::testing::AnyOf("relative", "absolute"));
      EXPECT_EQ(jk["tolerance_kind"], c.tolerance_kind == ToleranceKind::relative ? "relative" : "absolute");
      EXPECT_TRUE(jk["unit"].is_string());
      EXPECT_EQ(jk["unit"], c.unit);
      EXPECT_TRUE(jk["source"].is_string());
      EXPECT_EQ(jk["source"], c.source);
      EXPECT_TRUE(jk["passed"].is_boolean());
      EXPECT_EQ(jk["passed"].get<bool>(), c.passed);
      if (std::isfinite(c.measured)) {
        EXPECT_DOUBLE_EQ(jk["measured"].get<double>(), c.measured);
      }
      EXPECT_DOUBLE_EQ(jk["reference"].get<double>(), c.reference);
      EXPECT_DOUBLE_EQ(jk["tolerance"].get<double>(), c.tolerance);
      // Extension: the comparison is written too.
      if (jk.contains("comparison")) {
        EXPECT_THAT(jk["comparison"].get<std::string>(), ::testing::AnyOf("within", "at_least", "at_most"));
      }
      ++n_checks;
    }
  }
  EXPECT_EQ(n_checks, 6u);
  // The "passed" and "failed" counts add up to the number of checks and agree with the check flags.
  int flagged = 0;
  for (const auto& jc : j["cases"])
    for (const auto& jk : jc["checks"]) flagged += jk["passed"].get<bool>() ? 1 : 0;
  EXPECT_EQ(flagged, j["passed"].get<int>());
  EXPECT_EQ(j["passed"].get<int>() + j["failed"].get<int>(), 6);
}

TEST(ReportJson, EmptyReport) {
  Report r;
  r.tier = "full";
  const json j = json::parse(sph::verify::to_json(r));
  EXPECT_EQ(j["tier"], "full");
  EXPECT_TRUE(j["cases"].is_array());
  EXPECT_TRUE(j["cases"].empty());
  EXPECT_EQ(j["passed"], 0);
  EXPECT_EQ(j["failed"], 0);
}

TEST(ReportJson, NaNMeasuredIsNullAndFails) {
  const Report r = sample_report();
  const Check& c = r.cases[1].checks[1];
  EXPECT_TRUE(std::isnan(c.measured));
  EXPECT_FALSE(c.passed);
  const std::string text = sph::verify::to_json(r);
  EXPECT_THAT(text, Not(HasSubstr("NaN")));
  EXPECT_THAT(text, Not(HasSubstr("nan")));
  const json j = json::parse(text);
  const auto& jk = j["cases"][1]["checks"][1];
  EXPECT_EQ(jk["name"], "settlement");
  EXPECT_TRUE(jk["measured"].is_null());
  EXPECT_EQ(jk["passed"], false);
  // Infinite values are null too (JSON has no infinity).
  Report r2;
  r2.tier = "quick";
  CheckList cl("gamma");
  cl.absolute("diverged", kInf, 0.0, 1.0, "-", "x");
  cl.absolute("bad reference", 1.0, -kInf, 1.0, "-", "x");
  r2.cases.push_back({"gamma", "", "", 0.0, cl.checks(), {}, {}, ""});
  const json j2 = json::parse(sph::verify::to_json(r2));
  EXPECT_TRUE(j2["cases"][0]["checks"][0]["measured"].is_null());
  EXPECT_TRUE(j2["cases"][0]["checks"][1]["reference"].is_null());
  EXPECT_EQ(j2["failed"], 2);
}

TEST(ReportJson, ReadJsonRoundTrip) {
  Report r = sample_report();
  r.jobs = 2;
  r.wall_seconds = 12.5;
  r.cases[0].threads = 1;
  r.cases[1].error = "";
  CaseResult broken;
  broken.name = "broken";
  broken.error = "test.toml: key 'material.E' is missing";
  CheckList cl("broken");
  cl.add("case ran", 0.0, 1.0, 0.0, ToleranceKind::absolute, "", "the case must set up and run");
  broken.checks = cl.checks();
  r.cases.push_back(broken);

  const Report back = sph::verify::read_json(sph::verify::to_json(r));
  EXPECT_EQ(back.tier, r.tier);
  EXPECT_EQ(back.jobs, 2);
  EXPECT_EQ(back.wall_seconds, 12.5);
  EXPECT_EQ(back.passed(), r.passed());
  EXPECT_EQ(back.failed(), r.failed());
  ASSERT_EQ(back.cases.size(), r.cases.size());
  for (std::size_t ci = 0; ci < r.cases.size(); ++ci) {
    const auto &a = r.cases[ci], &b = back.cases[ci];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.summary, a.summary);
    EXPECT_EQ(b.case_file, a.case_file);
    EXPECT_EQ(b.wall_seconds, a.wall_seconds);
    EXPECT_EQ(b.error, a.error);
    EXPECT_EQ(b.threads, a.threads);
    EXPECT_EQ(b.figures, a.figures);
    ASSERT_EQ(b.infos.size(), a.infos.size());
    for (std::size_t i = 0; i < a.infos.size(); ++i) {
      EXPECT_EQ(b.infos[i].name, a.infos[i].name);
      EXPECT_EQ(b.infos[i].value, a.infos[i].value);
      EXPECT_EQ(b.infos[i].unit, a.infos[i].unit);
      EXPECT_EQ(b.infos[i].note, a.infos[i].note);
    }
    ASSERT_EQ(b.checks.size(), a.checks.size());
    for (std::size_t k = 0; k < a.checks.size(); ++k) {
      const Check &x = a.checks[k], &y = b.checks[k];
      EXPECT_EQ(y.case_name, x.case_name);
      EXPECT_EQ(y.name, x.name);
      if (std::isnan(x.measured)) {
        EXPECT_TRUE(std::isnan(y.measured));
      } else {
        EXPECT_EQ(y.measured, x.measured);  // exact: nlohmann writes doubles round-trip
      }
      EXPECT_EQ(y.reference, x.reference);
      EXPECT_EQ(y.tolerance, x.tolerance);
      EXPECT_EQ(y.tolerance_kind, x.tolerance_kind);
      EXPECT_EQ(y.comparison, x.comparison);
      EXPECT_EQ(y.unit, x.unit);
      EXPECT_EQ(y.source, x.source);
      EXPECT_EQ(y.passed, x.passed);
    }
  }
  // And once more: a second round trip gives the same text.
  EXPECT_EQ(sph::verify::to_json(back), sph::verify::to_json(r));
}

TEST(ReportJson, ReadJsonRejectsMalformedInput) {
  EXPECT_ANY_THROW((void)sph::verify::read_json("{not json"));
  EXPECT_ANY_THROW((void)sph::verify::read_json(R"({"cases": []})"));  // no tier
  json j = json::parse(sph::verify::to_json(sample_report()));
  j["cases"][0]["checks"][0]["tolerance_kind"] = "percent";
  try {
    (void)sph::verify::read_json(j.dump());
    ADD_FAILURE() << "bad tolerance_kind accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("percent"));
  }
  json k = json::parse(sph::verify::to_json(sample_report()));
  k["cases"][0]["checks"][0].erase("passed");
  EXPECT_ANY_THROW((void)sph::verify::read_json(k.dump()));
  // Extra keys are allowed (extensions).
  json e = json::parse(sph::verify::to_json(sample_report()));
  e["machine"] = "ci";
  e["cases"][0]["checks"][0]["note"] = "extra";
  EXPECT_NO_THROW((void)sph::verify::read_json(e.dump()));
}

TEST(ReportCounts, PassedAndFailed) {
  const Report r = sample_report();
  EXPECT_EQ(r.passed(), 4);
  EXPECT_EQ(r.failed(), 2);
  Report empty;
  EXPECT_EQ(empty.passed(), 0);
  EXPECT_EQ(empty.failed(), 0);
}

TEST(ReportJunit, OneTestcasePerCheckAndFailures) {
  Report r = sample_report();
  r.cases[0].checks[0].name = "a < b & \"c\"";  // must be escaped
  const std::string x = sph::verify::to_junit(r);
  EXPECT_THAT(x, HasSubstr("<?xml"));
  EXPECT_EQ(count_of(x, "<testcase "), 6u);
  EXPECT_EQ(count_of(x, "</testcase>"), 6u);
  EXPECT_EQ(count_of(x, "<failure "), 2u);
  EXPECT_EQ(count_of(x, "<testsuite "), 2u);
  EXPECT_THAT(x, HasSubstr("tests=\"6\" failures=\"2\""));
  EXPECT_THAT(x, HasSubstr("name=\"a &lt; b &amp; &quot;c&quot;\""));
  EXPECT_THAT(x, Not(HasSubstr("a < b")));
  // The failures are on the failing checks, and only there.
  auto testcase_of = [&](const std::string& name) {
    const auto at = x.find("name=\"" + name + "\"");
    EXPECT_NE(at, std::string::npos) << name;
    return at == std::string::npos ? std::string() : x.substr(at, x.find("</testcase>", at) - at);
  };
  EXPECT_THAT(testcase_of("L2 error"), HasSubstr("<failure"));
  EXPECT_THAT(testcase_of("observed order"), Not(HasSubstr("<failure")));
  const auto settle = x.find("name=\"settlement\"");
  ASSERT_NE(settle, std::string::npos);
  const std::string settle_case = x.substr(settle, x.find("</testcase>", settle) - settle);
  EXPECT_THAT(settle_case, HasSubstr("<failure"));
  EXPECT_THAT(settle_case, HasSubstr("measured nan"));
  const auto kint = x.find("name=\"zero gradient\"");
  ASSERT_NE(kint, std::string::npos);
  EXPECT_THAT(x.substr(kint, x.find("</testcase>", kint) - kint), Not(HasSubstr("<failure")));
}

TEST(ReportMarkdown, OneRowPerCheckWithResult) {
  Report r = sample_report();
  r.cases[1].checks[0].name = "pressure | base";  // a pipe would break the table unless escaped
  const std::string md = sph::verify::to_markdown(r);
  EXPECT_THAT(md, HasSubstr("4 passed, 2 failed"));
  std::istringstream in(md);
  std::string line;
  int pass_rows = 0, fail_rows = 0;
  std::set<std::string> seen;
  while (std::getline(in, line)) {
    const bool is_pass = line.find("| PASS |") != std::string::npos;
    const bool is_fail = line.find("| **FAIL** |") != std::string::npos;
    if (!is_pass && !is_fail) continue;
    pass_rows += is_pass;
    fail_rows += is_fail;
    for (const auto& c : r.cases)
      for (const auto& k : c.checks) {
        std::string name = k.name;
        if (name == "pressure | base") name = "pressure \\| base";
        if (line.rfind("| " + c.name + " | " + name + " |", 0) == 0) {
          seen.insert(c.name + "/" + k.name);
          EXPECT_EQ(is_pass, k.passed) << line;
        }
      }
  }
  EXPECT_EQ(pass_rows, 4);
  EXPECT_EQ(fail_rows, 2);
  EXPECT_EQ(seen.size(), 6u);
  // The case page of one case has its own rows and the info table.
  const std::string page = sph::verify::case_page(r.cases[0]);
  EXPECT_EQ(count_of(page, "| PASS |"), 3u);
  EXPECT_EQ(count_of(page, "| **FAIL** |"), 1u);
  EXPECT_THAT(page, HasSubstr("paper Eq. 4 integral"));
  EXPECT_THAT(page, HasSubstr("alpha/fig.png"));
}

TEST(ReportMarkdown, CaseErrorIsShown) {
  Report r;
  r.tier = "quick";
  CaseResult c;
  c.name = "broken";
  c.error = "test.toml: key 'x' is missing";
  CheckList cl("broken");
  cl.add("case ran", 0.0, 1.0, 0.0, ToleranceKind::absolute, "", "the case must set up and run");
  c.checks = cl.checks();
  r.cases.push_back(c);
  EXPECT_EQ(r.failed(), 1);
  EXPECT_THAT(sph::verify::to_markdown(r), HasSubstr("key 'x' is missing"));
  EXPECT_THAT(sph::verify::to_terminal(r), HasSubstr("ERROR"));
  const json j = json::parse(sph::verify::to_json(r));
  EXPECT_EQ(j["cases"][0]["error"], c.error);
  EXPECT_EQ(j["failed"], 1);
}

TEST(ReportFiles, WriteReportWritesEveryFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("sph_test_report_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Report r = sample_report();
  sph::verify::write_report(r, dir);
  for (const char* f : {"summary.json", "summary.md", "junit.xml", "alpha.md", "beta.md"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream in(dir / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), sph::verify::to_json(r));
  std::filesystem::remove_all(dir);
}

// ---- the pass rule -------------------------------------------------------------------------------------

TEST(PassRule, WithinAbsolute) {
  // Values exactly representable in binary, so the edge is exact.
  EXPECT_TRUE(passes(1.25, 1.0, 0.25, ToleranceKind::absolute, Comparison::within));
  EXPECT_TRUE(passes(0.75, 1.0, 0.25, ToleranceKind::absolute, Comparison::within));
  EXPECT_TRUE(passes(1.0, 1.0, 0.0, ToleranceKind::absolute, Comparison::within));
  EXPECT_FALSE(passes(std::nextafter(1.25, 2.0), 1.0, 0.25, ToleranceKind::absolute, Comparison::within));
  EXPECT_FALSE(passes(std::nextafter(0.75, 0.0), 1.0, 0.25, ToleranceKind::absolute, Comparison::within));
  EXPECT_FALSE(passes(std::nextafter(1.0, 2.0), 1.0, 0.0, ToleranceKind::absolute, Comparison::within));
  // An absolute tolerance does not scale with the reference.
  EXPECT_FALSE(passes(1000.5, 1000.0, 0.25, ToleranceKind::absolute, Comparison::within));
}

TEST(PassRule, WithinRelative) {
  // tol_abs = 0.25 * |2| = 0.5
  EXPECT_TRUE(passes(2.5, 2.0, 0.25, ToleranceKind::relative, Comparison::within));
  EXPECT_TRUE(passes(1.5, 2.0, 0.25, ToleranceKind::relative, Comparison::within));
  EXPECT_FALSE(passes(std::nextafter(2.5, 3.0), 2.0, 0.25, ToleranceKind::relative, Comparison::within));
  EXPECT_FALSE(passes(std::nextafter(1.5, 1.0), 2.0, 0.25, ToleranceKind::relative, Comparison::within));
  // A negative reference uses |reference|: tol_abs = 0.5 * 2 = 1.
  EXPECT_TRUE(passes(-3.0, -2.0, 0.5, ToleranceKind::relative, Comparison::within));
  EXPECT_TRUE(passes(-1.0, -2.0, 0.5, ToleranceKind::relative, Comparison::within));
  EXPECT_FALSE(passes(-3.5, -2.0, 0.5, ToleranceKind::relative, Comparison::within));
  // Relative to a zero reference only an exact zero passes.
  EXPECT_TRUE(passes(0.0, 0.0, 0.1, ToleranceKind::relative, Comparison::within));
  EXPECT_FALSE(passes(1e-300, 0.0, 0.1, ToleranceKind::relative, Comparison::within));
  // The relative tolerance scales with the reference.
  EXPECT_TRUE(passes(1010.0, 1000.0, 0.01, ToleranceKind::relative, Comparison::within));
  EXPECT_FALSE(passes(1010.0, 1000.0, 0.01, ToleranceKind::absolute, Comparison::within));
}

TEST(PassRule, AtLeast) {
  // measured >= reference - tol_abs
  EXPECT_TRUE(passes(1.75, 2.0, 0.25, ToleranceKind::absolute, Comparison::at_least));
  EXPECT_FALSE(passes(std::nextafter(1.75, 0.0), 2.0, 0.25, ToleranceKind::absolute, Comparison::at_least));
  EXPECT_TRUE(passes(100.0, 2.0, 0.25, ToleranceKind::absolute, Comparison::at_least));  // one-sided
  EXPECT_TRUE(passes(1.5, 2.0, 0.25, ToleranceKind::relative, Comparison::at_least));    // 2 - 0.5
  EXPECT_FALSE(passes(std::nextafter(1.5, 0.0), 2.0, 0.25, ToleranceKind::relative, Comparison::at_least));
  EXPECT_TRUE(passes(2.0, 2.0, 0.0, ToleranceKind::absolute, Comparison::at_least));
}

TEST(PassRule, AtMost) {
  // measured <= reference + tol_abs
  EXPECT_TRUE(passes(2.25, 2.0, 0.25, ToleranceKind::absolute, Comparison::at_most));
  EXPECT_FALSE(passes(std::nextafter(2.25, 3.0), 2.0, 0.25, ToleranceKind::absolute, Comparison::at_most));
  EXPECT_TRUE(passes(-100.0, 2.0, 0.25, ToleranceKind::absolute, Comparison::at_most));  // one-sided
  EXPECT_TRUE(passes(2.5, 2.0, 0.25, ToleranceKind::relative, Comparison::at_most));
  EXPECT_FALSE(passes(std::nextafter(2.5, 3.0), 2.0, 0.25, ToleranceKind::relative, Comparison::at_most));
  EXPECT_TRUE(passes(0.0, 0.0, 0.0, ToleranceKind::absolute, Comparison::at_most));
  EXPECT_FALSE(passes(1e-300, 0.0, 0.0, ToleranceKind::absolute, Comparison::at_most));
}

TEST(PassRule, NonFiniteMeasuredAlwaysFails) {
  for (auto kind : {ToleranceKind::absolute, ToleranceKind::relative})
    for (auto cmp : {Comparison::within, Comparison::at_least, Comparison::at_most}) {
      EXPECT_FALSE(passes(kNaN, 1.0, kInf, kind, cmp));
      EXPECT_FALSE(passes(kInf, 1.0, kInf, kind, cmp));
      EXPECT_FALSE(passes(-kInf, 1.0, kInf, kind, cmp));
      EXPECT_FALSE(passes(kNaN, 1.0, 1.0, kind, cmp));
    }
  // A NaN reference or tolerance cannot pass either.
  EXPECT_FALSE(passes(1.0, kNaN, 1.0, ToleranceKind::absolute, Comparison::within));
  EXPECT_FALSE(passes(1.0, 1.0, kNaN, ToleranceKind::absolute, Comparison::within));
}

TEST(PassRule, CheckListHelpersSetKindComparisonAndResult) {
  CheckList cl("c");
  const auto& a = cl.relative("r", 1.5, 2.0, 0.25, "m", "s1");
  EXPECT_EQ(a.tolerance_kind, ToleranceKind::relative);
  EXPECT_EQ(a.comparison, Comparison::within);
  EXPECT_TRUE(a.passed);
  EXPECT_EQ(a.case_name, "c");
  const auto& b = cl.absolute("a", 1.5, 2.0, 0.25, "m", "s2");
  EXPECT_EQ(b.tolerance_kind, ToleranceKind::absolute);
  EXPECT_FALSE(b.passed);
  const auto& c = cl.at_least("l", 1.75, 2.0, 0.25, "-", "s3");
  EXPECT_EQ(c.comparison, Comparison::at_least);
  EXPECT_EQ(c.tolerance_kind, ToleranceKind::absolute);
  EXPECT_TRUE(c.passed);
  const auto& d = cl.at_most("m", 2.5, 2.0, 0.25, "-", "s4");
  EXPECT_EQ(d.comparison, Comparison::at_most);
  EXPECT_FALSE(d.passed);
  ASSERT_EQ(cl.checks().size(), 4u);
  EXPECT_EQ(cl.checks()[3].source, "s4");
  EXPECT_EQ(cl.checks()[3].unit, "-");
  EXPECT_STREQ(sph::verify::to_string(ToleranceKind::relative), "relative");
  EXPECT_STREQ(sph::verify::to_string(ToleranceKind::absolute), "absolute");
  EXPECT_STREQ(sph::verify::to_string(Comparison::at_least), "at_least");
  EXPECT_STREQ(sph::verify::to_string(Comparison::at_most), "at_most");
  EXPECT_STREQ(sph::verify::to_string(Comparison::within), "within");
}

// ---- the registry and the CTest list -------------------------------------------------------------------

/// The names in `set(SPH_QUICK_CASES ...)` of verification/tests/CMakeLists.txt (comments stripped).
std::vector<std::string> quick_cases_in_cmake() {
  const std::filesystem::path file =
      std::filesystem::path(SPH_SOURCE_DIR) / "verification" / "tests" / "CMakeLists.txt";
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << "cannot read " << file;
  std::string text, line;
  while (std::getline(in, line)) text += line.substr(0, line.find('#')) + "\n";
  const std::string key = "set(SPH_QUICK_CASES";
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos) << file << " has no " << key;
  if (at == std::string::npos) return {};
  const auto end = text.find(')', at);
  std::istringstream words(text.substr(at + key.size(), end - at - key.size()));
  std::vector<std::string> names;
  for (std::string w; words >> w;) names.push_back(w);
  return names;
}

TEST(Registry, QuickCasesListInCMakeMatchesTheRegistry) {
  const auto listed = quick_cases_in_cmake();
  std::vector<std::string> registered;
  for (const auto& c : sph::verify::registered_cases()) registered.push_back(c.name);
  EXPECT_FALSE(registered.empty());
  std::set<std::string> unique(listed.begin(), listed.end());
  EXPECT_EQ(unique.size(), listed.size()) << "a case is listed twice in SPH_QUICK_CASES";
  std::vector<std::string> a = listed, b = registered;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b) << "SPH_QUICK_CASES in verification/tests/CMakeLists.txt must name exactly the cases of "
                     "verification/src/registry.cpp";
}

TEST(Registry, CasesAreUniqueAndFindable) {
  std::set<std::string> names;
  for (const auto& c : sph::verify::registered_cases()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    EXPECT_FALSE(c.summary.empty()) << c.name;
    EXPECT_TRUE(static_cast<bool>(c.make)) << c.name;
    EXPECT_EQ(&sph::verify::find_case(c.name), &c);
  }
  try {
    (void)sph::verify::find_case("no_such_case");
    ADD_FAILURE() << "unknown case accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("no_such_case"));
    for (const auto& n : names) EXPECT_THAT(std::string(e.what()), HasSubstr(n));
  }
}

// Cases run two at a time give the same report as one at a time: the same cases in the same order with the same
// numbers, each case on half the threads.
TEST(Runner, JobsKeepTheOrderAndTheNumbers) {
  const auto dir = std::filesystem::temp_directory_path() / ("sph_jobs_test_" + std::to_string(::getpid()));
  sph::verify::VerifyOptions opt;
  opt.tier = "quick";
  opt.cases = {"kernel_consistency", "approximation_convergence"};
  opt.cases_dir = std::filesystem::path(SPH_SOURCE_DIR) / "verification" / "cases";
  opt.figures = false;
  opt.quiet = true;
  opt.threads = 2;
  opt.report_dir = dir / "one";
  const Report one = sph::verify::run_verification(opt);
  opt.jobs = 2;
  opt.report_dir = dir / "two";
  // A previous report that times approximation_convergence as the longer case: the workers start it first, and the
  // report must still list the cases in the order asked for.
  std::filesystem::create_directories(opt.report_dir);
  std::ofstream(opt.report_dir / "summary.json")
      << R"({"tier": "quick", "passed": 0, "failed": 0, "cases": [)"
      << R"({"name": "kernel_consistency", "wall_seconds": 0.1, "checks": []},)"
      << R"({"name": "approximation_convergence", "wall_seconds": 50.0, "checks": []}]})";
  ASSERT_EQ(sph::verify::start_order({"kernel_consistency", "approximation_convergence"},
                                     {{"kernel_consistency", 0.1}, {"approximation_convergence", 50.0}}),
            (std::vector<std::size_t>{1, 0}));
  const Report two = sph::verify::run_verification(opt);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(one.jobs, 1);
  EXPECT_EQ(two.jobs, 2);
  ASSERT_EQ(two.cases.size(), 2u);
  ASSERT_EQ(one.cases.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(two.cases[c].name, opt.cases[c]);
    EXPECT_EQ(one.cases[c].name, opt.cases[c]);
    EXPECT_TRUE(two.cases[c].error.empty()) << two.cases[c].error;
    EXPECT_EQ(two.cases[c].threads, 1);
    EXPECT_EQ(one.cases[c].threads, 2);
    ASSERT_EQ(two.cases[c].checks.size(), one.cases[c].checks.size());
    EXPECT_FALSE(two.cases[c].checks.empty());
    for (std::size_t k = 0; k < one.cases[c].checks.size(); ++k) {
      EXPECT_EQ(two.cases[c].checks[k].name, one.cases[c].checks[k].name);
      EXPECT_EQ(two.cases[c].checks[k].measured, one.cases[c].checks[k].measured) << two.cases[c].checks[k].name;
    }
  }
  opt.jobs = 0;
  EXPECT_THROW((void)sph::verify::run_verification(opt), std::invalid_argument);
  opt.jobs = 2;  // a case named twice would run twice at once into the same folder
  opt.cases = {"kernel_consistency", "kernel_consistency"};
  try {
    (void)sph::verify::run_verification(opt);
    ADD_FAILURE() << "a case given twice was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("kernel_consistency"));
  }
}

TEST(Runner, StartOrderPutsUnknownThenLongestFirst) {
  using sph::verify::start_order;
  const std::vector<std::string> names{"a", "b", "c", "d", "e"};
  EXPECT_EQ(start_order(names, {}), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(start_order(names, {{"a", 1.0}, {"b", 30.0}, {"d", 5.0}, {"e", 30.0}}),
            (std::vector<std::size_t>{2, 1, 4, 3, 0}));  // c unknown; b and e tie and keep their order
  EXPECT_EQ(start_order(names, {{"a", 1.0}, {"b", std::nan("")}, {"e", 2.0}}),
            (std::vector<std::size_t>{1, 2, 3, 4, 0}));  // b (NaN), c and d unknown, in their order; then e, a
}

}  // namespace
