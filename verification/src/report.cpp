#include "report.hpp"

#include <sph/io/xml.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace sph::verify {

using nlohmann::json;

int Report::passed() const {
  int n = 0;
  for (const auto& c : cases)
    for (const auto& k : c.checks) n += k.passed ? 1 : 0;
  return n;
}

int Report::failed() const {
  int n = 0;
  for (const auto& c : cases)
    for (const auto& k : c.checks) n += k.passed ? 0 : 1;
  return n;
}

namespace {

/// JSON has no NaN/Inf: write them as null (a reader sees "no number", never a fake one).
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
double from_number(const json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

std::string num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", x);
}

std::string tolerance_text(const Check& c) {
  const char* op = c.comparison == Comparison::within     ? "±"
                   : c.comparison == Comparison::at_least ? "≥ ref −"
                                                          : "≤ ref +";
  if (c.tolerance_kind == ToleranceKind::relative) return fmt::format("{} {}%", op, num(100.0 * c.tolerance));
  return fmt::format("{} {}", op, num(c.tolerance));
}

std::string escape_md(std::string s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|')
      out += "\\|";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

std::string check_table(const std::vector<Check>& checks, bool with_case) {
  std::string s = with_case ? "| case | check | measured | reference | tolerance | unit | source | result |\n"
                              "|---|---|---|---|---|---|---|---|\n"
                            : "| check | measured | reference | tolerance | unit | source | result |\n"
                              "|---|---|---|---|---|---|---|\n";
  for (const auto& c : checks) {
    if (with_case) s += "| " + escape_md(c.case_name) + " ";
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", escape_md(c.name), num(c.measured), num(c.reference),
                     tolerance_text(c), escape_md(c.unit), escape_md(c.source), c.passed ? "PASS" : "**FAIL**");
  }
  return s;
}

std::string info_table(const std::vector<Info>& infos) {
  std::string s = "| quantity | value | unit | note |\n|---|---|---|---|\n";
  for (const auto& i : infos)
    s += fmt::format("| {} | {} | {} | {} |\n", escape_md(i.name), num(i.value), escape_md(i.unit), escape_md(i.note));
  return s;
}

}  // namespace

std::string to_json(const Report& r) {
  json cases = json::array();
  for (const auto& c : r.cases) {
    json checks = json::array();
    for (const auto& k : c.checks)
      checks.push_back({{"name", k.name},
                        {"measured", number(k.measured)},
                        {"reference", number(k.reference)},
                        {"tolerance", number(k.tolerance)},
                        {"tolerance_kind", to_string(k.tolerance_kind)},
                        {"comparison", to_string(k.comparison)},
                        {"unit", k.unit},
                        {"source", k.source},
                        {"passed", k.passed}});
    json infos = json::array();
    for (const auto& i : c.infos)
      infos.push_back({{"name", i.name}, {"value", number(i.value)}, {"unit", i.unit}, {"note", i.note}});
    json jc = {{"name", c.name},       {"wall_seconds", c.wall_seconds}, {"checks", checks},
               {"summary", c.summary}, {"case_file", c.case_file},       {"info", infos},
               {"figures", c.figures}};
    if (!c.error.empty()) jc["error"] = c.error;
    if (c.threads > 0) jc["threads"] = c.threads;
    cases.push_back(std::move(jc));
  }
  json j = {{"tier", r.tier},       {"cases", cases}, {"passed", r.passed()},
            {"failed", r.failed()}, {"jobs", r.jobs}, {"wall_seconds", r.wall_seconds}};
  return j.dump(2) + "\n";
}

Report read_json(const std::string& text) {
  const json j = json::parse(text);
  Report r;
  r.tier = j.at("tier").get<std::string>();
  r.jobs = j.value("jobs", 1);
  r.wall_seconds = j.value("wall_seconds", 0.0);
  for (const auto& jc : j.at("cases")) {
    CaseResult c;
    c.name = jc.at("name").get<std::string>();
    c.wall_seconds = jc.at("wall_seconds").get<double>();
    c.summary = jc.value("summary", "");
    c.case_file = jc.value("case_file", "");
    c.error = jc.value("error", "");
    c.threads = jc.value("threads", 0);
    for (const auto& jk : jc.at("checks")) {
      Check k;
      k.case_name = c.name;
      k.name = jk.at("name").get<std::string>();
      k.measured = from_number(jk.at("measured"));
      k.reference = from_number(jk.at("reference"));
      k.tolerance = from_number(jk.at("tolerance"));
      const auto kind = jk.at("tolerance_kind").get<std::string>();
      if (kind != "relative" && kind != "absolute")
        throw std::runtime_error("summary.json: bad tolerance_kind " + kind);
      k.tolerance_kind = kind == "relative" ? ToleranceKind::relative : ToleranceKind::absolute;
      const auto cmp = jk.value("comparison", "within");
      k.comparison = cmp == "at_least"  ? Comparison::at_least
                     : cmp == "at_most" ? Comparison::at_most
                                        : Comparison::within;
      k.unit = jk.at("unit").get<std::string>();
      k.source = jk.at("source").get<std::string>();
      k.passed = jk.at("passed").get<bool>();
      c.checks.push_back(std::move(k));
    }
    if (jc.contains("info"))
      for (const auto& ji : jc.at("info"))
        c.infos.push_back({ji.at("name").get<std::string>(), from_number(ji.at("value")), ji.value("unit", ""),
                           ji.value("note", "")});
    if (jc.contains("figures")) c.figures = jc.at("figures").get<std::vector<std::string>>();
    r.cases.push_back(std::move(c));
  }
  return r;
}

std::string to_markdown(const Report& r) {
  std::string s = fmt::format("# sph-geo verification report\n\nTier: **{}** — {} passed, {} failed.\n\n", r.tier,
                              r.passed(), r.failed());
  if (r.wall_seconds > 0.0)
    s += fmt::format(
        "Wall time {:.1f} s, {} case(s) at a time; each case's wall time below was measured beside the "
        "others running then.\n\n",
        r.wall_seconds, r.jobs);
  s += "| case | checks | failed | wall time [s] | page |\n|---|---|---|---|---|\n";
  for (const auto& c : r.cases) {
    int f = 0;
    for (const auto& k : c.checks) f += k.passed ? 0 : 1;
    s += fmt::format("| {} | {} | {} | {:.2f} | [{}.md]({}.md) |\n", c.name, c.checks.size(), f, c.wall_seconds, c.name,
                     c.name);
  }
  s += "\n## Checks\n\n";
  std::vector<Check> all;
  for (const auto& c : r.cases) all.insert(all.end(), c.checks.begin(), c.checks.end());
  s += check_table(all, true);
  for (const auto& c : r.cases)
    if (!c.error.empty()) s += fmt::format("\n**{} could not run:** {}\n", c.name, escape_md(c.error));
  return s;
}

std::string case_page(const CaseResult& c) {
  std::string s =
      fmt::format("# {}\n\n{}\n\nCase file: `{}` — wall time {:.2f} s{}\n\n", c.name, c.summary, c.case_file,
                  c.wall_seconds, c.threads > 0 ? fmt::format(" on {} thread(s)", c.threads) : "");
  if (!c.error.empty()) s += fmt::format("**The case could not run:** {}\n\n", escape_md(c.error));
  s += "## Checks\n\n" + check_table(c.checks, false);
  if (!c.infos.empty()) s += "\n## Information (no pass/fail)\n\n" + info_table(c.infos);
  if (!c.figures.empty()) {
    s += "\n## Figures\n\n";
    for (const auto& f : c.figures) s += fmt::format("![{}]({})\n\n", f, f);
  }
  return s;
}

std::string to_junit(const Report& r) {
  std::string s = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"sph-geo verify {}\" "
      "tests=\"{}\" failures=\"{}\">\n",
      sph::io::xml_escape(r.tier), r.passed() + r.failed(), r.failed());
  for (const auto& c : r.cases) {
    int f = 0;
    for (const auto& k : c.checks) f += k.passed ? 0 : 1;
    s += fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" time=\"{:.3f}\">\n",
                     sph::io::xml_escape(c.name), c.checks.size(), f, c.wall_seconds);
    for (const auto& k : c.checks) {
      s += fmt::format("    <testcase classname=\"{}\" name=\"{}\">", sph::io::xml_escape(c.name),
                       sph::io::xml_escape(k.name));
      if (!k.passed)
        s += fmt::format("<failure message=\"measured {} vs reference {} ({} {})\">{}</failure>", num(k.measured),
                         num(k.reference), sph::io::xml_escape(tolerance_text(k)), sph::io::xml_escape(k.unit),
                         sph::io::xml_escape(k.source));
      s += "</testcase>\n";
    }
    s += "  </testsuite>\n";
  }
  s += "</testsuites>\n";
  return s;
}

std::string to_terminal(const Report& r) {
  std::size_t wc = 4, wn = 5;
  for (const auto& c : r.cases)
    for (const auto& k : c.checks) {
      wc = std::max(wc, k.case_name.size());
      wn = std::max(wn, k.name.size());
    }
  wn = std::min<std::size_t>(wn, 60);
  std::string s = fmt::format("{:<{}}  {:<{}}  {:>12}  {:>12}  {:<16}  {}\n", "case", wc, "check", wn, "measured",
                              "reference", "tolerance", "result");
  for (const auto& c : r.cases) {
    for (const auto& k : c.checks)
      s += fmt::format("{:<{}}  {:<{}}  {:>12}  {:>12}  {:<16}  {}\n", k.case_name, wc, k.name.substr(0, 60), wn,
                       num(k.measured), num(k.reference), tolerance_text(k), k.passed ? "PASS" : "FAIL");
    if (!c.error.empty()) s += fmt::format("{}: ERROR {}\n", c.name, c.error);
  }
  s += fmt::format("\n{} passed, {} failed\n", r.passed(), r.failed());
  return s;
}

void write_report(const Report& r, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  auto put = [&](const std::string& name, const std::string& text) {
    const auto tmp = dir / (name + ".tmp");
    {
      std::ofstream f(tmp);
      if (!f) throw std::runtime_error("cannot write " + (dir / name).string());
      f << text;
    }
    std::filesystem::rename(tmp, dir / name);
  };
  put("summary.json", to_json(r));
  put("summary.md", to_markdown(r));
  put("junit.xml", to_junit(r));
  for (const auto& c : r.cases) put(c.name + ".md", case_page(c));
}

}  // namespace sph::verify
