// io::Config: typed reads, error messages that name the file, key, value and range, and unused-key checks.
#include <sph/io/case_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using sph::io::Bounds;
using sph::io::CaseFileError;
using sph::io::Config;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

/// The message of the CaseFileError thrown by `f`; fails the test when nothing (or something else) is thrown.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CaseFileError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected CaseFileError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected CaseFileError, nothing was thrown";
  return {};
}

constexpr const char* kText = R"(
case = "column"
dims = 2
ratio = 1.5
count = 7
enabled = true
kernel = "wendland_c2"
spacings = [0.1, 0.05, 2]
names = ["soil", "water"]
huge = 1e300
not_a_number = nan

[material]
E = 1.0e7
nu = 0.3
model = "drucker_prager"

[material.yield]
cohesion = 0.0
phi_deg = 30

[[layers]]
thickness = 1.0
name = "top"

[[layers]]
thickness = 2.5
name = "bottom"
)";

TEST(CaseFile, ReadsEveryType) {
  const auto c = Config::parse(kText, "test.toml");
  EXPECT_EQ(c.source(), "test.toml");
  EXPECT_EQ(c.path(), "");
  EXPECT_EQ(c.string("case"), "column");
  EXPECT_EQ(c.integer("dims"), 2);
  EXPECT_DOUBLE_EQ(c.real("ratio"), 1.5);
  EXPECT_DOUBLE_EQ(c.real("count"), 7.0);  // an integer is a number
  EXPECT_TRUE(c.boolean("enabled"));
  EXPECT_EQ(c.choice("kernel", {"cubic_spline", "wendland_c2"}), "wendland_c2");
  EXPECT_EQ(c.reals("spacings"), (std::vector<double>{0.1, 0.05, 2.0}));
  EXPECT_EQ(c.strings("names"), (std::vector<std::string>{"soil", "water"}));
  EXPECT_DOUBLE_EQ(c.real("huge"), 1e300);

  const auto m = c.table("material");
  EXPECT_EQ(m.path(), "material");
  EXPECT_DOUBLE_EQ(m.real("E", Bounds::positive()), 1.0e7);
  EXPECT_DOUBLE_EQ(m.real("nu", Bounds::half_open(0.0, 0.5)), 0.3);
  EXPECT_EQ(m.string("model"), "drucker_prager");
  const auto y = m.table("yield");
  EXPECT_EQ(y.path(), "material.yield");
  EXPECT_DOUBLE_EQ(y.real("cohesion", Bounds::non_negative()), 0.0);
  EXPECT_EQ(y.integer("phi_deg", 0, 90), 30);

  const auto layers = c.tables("layers");
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_EQ(layers[0].path(), "layers[0]");
  EXPECT_EQ(layers[1].path(), "layers[1]");
  EXPECT_DOUBLE_EQ(layers[0].real("thickness"), 1.0);
  EXPECT_EQ(layers[1].string("name"), "bottom");
  EXPECT_TRUE(c.tables("no_such_array").empty());
}

TEST(CaseFile, DefaultsOnlyWhenMissing) {
  const auto c = Config::parse(kText, "test.toml");
  EXPECT_TRUE(c.has("ratio"));
  EXPECT_FALSE(c.has("absent"));
  EXPECT_DOUBLE_EQ(c.real_or("absent", 4.5), 4.5);
  EXPECT_DOUBLE_EQ(c.real_or("ratio", 4.5), 1.5);
  EXPECT_EQ(c.integer_or("absent", -3), -3);
  EXPECT_EQ(c.integer_or("dims", -3), 2);
  EXPECT_FALSE(c.boolean_or("absent", false));
  EXPECT_TRUE(c.boolean_or("enabled", false));
  EXPECT_EQ(c.string_or("absent", "x"), "x");
  EXPECT_EQ(c.string_or("case", "x"), "column");
  EXPECT_EQ(c.choice_or("absent", {"a", "b"}, "b"), "b");
  // A present value is still checked against its bounds and type.
  EXPECT_THAT(error_of([&] { (void)c.real_or("ratio", 1.0, Bounds::closed(2.0, 3.0)); }), HasSubstr("'ratio'"));
  EXPECT_THAT(error_of([&] { (void)c.integer_or("case", 1); }), HasSubstr("must be an integer"));
  EXPECT_THAT(error_of([&] { (void)c.choice_or("kernel", {"a", "b"}, "a"); }), HasSubstr("a, b"));
}

TEST(CaseFile, MissingKeyNamesFileAndKey) {
  const auto c = Config::parse(kText, "test.toml");
  EXPECT_THAT(error_of([&] { (void)c.real("viscosity"); }),
              AllOf(HasSubstr("test.toml"), HasSubstr("'viscosity'"), HasSubstr("missing")));
  const auto m = c.table("material");
  EXPECT_THAT(error_of([&] { (void)m.real("density"); }),
              AllOf(HasSubstr("test.toml"), HasSubstr("material.density"), HasSubstr("missing")));
  const auto y = m.table("yield");
  EXPECT_THAT(error_of([&] { (void)y.boolean("dilatant"); }), HasSubstr("material.yield.dilatant"));
  const auto layers = c.tables("layers");
  EXPECT_THAT(error_of([&] { (void)layers[1].real("density"); }), HasSubstr("layers[1].density"));
  EXPECT_THAT(error_of([&] { (void)c.table("solver"); }), AllOf(HasSubstr("'solver'"), HasSubstr("missing")));
  EXPECT_THAT(error_of([&] { (void)c.string("title"); }), HasSubstr("'title'"));
  EXPECT_THAT(error_of([&] { (void)c.integer("steps"); }), HasSubstr("'steps'"));
  EXPECT_THAT(error_of([&] { (void)c.reals("dx"); }), HasSubstr("'dx'"));
  EXPECT_THAT(error_of([&] { (void)c.strings("sets"); }), HasSubstr("'sets'"));
}

TEST(CaseFile, WrongTypeNamesTheValue) {
  const auto c = Config::parse(kText, "test.toml");
  EXPECT_THAT(error_of([&] { (void)c.real("case"); }),
              AllOf(HasSubstr("test.toml"), HasSubstr("'case'"), HasSubstr("must be a number"), HasSubstr("string"),
                    HasSubstr("\"column\"")));
  EXPECT_THAT(error_of([&] { (void)c.integer("ratio"); }),
              AllOf(HasSubstr("'ratio'"), HasSubstr("must be an integer"), HasSubstr("float"), HasSubstr("1.5")));
  EXPECT_THAT(error_of([&] { (void)c.boolean("dims"); }),
              AllOf(HasSubstr("'dims'"), HasSubstr("true or false"), HasSubstr("integer 2")));
  EXPECT_THAT(error_of([&] { (void)c.string("enabled"); }),
              AllOf(HasSubstr("'enabled'"), HasSubstr("must be a string"), HasSubstr("true")));
  EXPECT_THAT(error_of([&] { (void)c.real("material"); }), AllOf(HasSubstr("'material'"), HasSubstr("table")));
  EXPECT_THAT(error_of([&] { (void)c.table("ratio"); }),
              AllOf(HasSubstr("'ratio'"), HasSubstr("must be a table"), HasSubstr("1.5")));
  EXPECT_THAT(error_of([&] { (void)c.reals("names"); }),
              AllOf(HasSubstr("'names'"), HasSubstr("array of numbers"), HasSubstr("\"soil\"")));
  EXPECT_THAT(error_of([&] { (void)c.reals("ratio"); }), AllOf(HasSubstr("array of numbers"), HasSubstr("1.5")));
  EXPECT_THAT(error_of([&] { (void)c.strings("spacings"); }),
              AllOf(HasSubstr("'spacings'"), HasSubstr("array of strings"), HasSubstr("0.1")));
  EXPECT_THAT(error_of([&] { (void)c.tables("material"); }),
              AllOf(HasSubstr("'material'"), HasSubstr("array of tables")));
  EXPECT_THAT(error_of([&] { (void)c.tables("spacings"); }), HasSubstr("array of tables"));
  EXPECT_THAT(error_of([&] { (void)c.choice("dims", {"a"}); }), HasSubstr("must be a string"));
}

TEST(CaseFile, OutOfRangeNamesKeyValueAndRange) {
  const auto c = Config::parse(kText, "test.toml");
  const auto m = c.table("material");
  EXPECT_THAT(error_of([&] { (void)m.real("nu", Bounds::half_open(0.0, 0.25)); }),
              AllOf(HasSubstr("test.toml"), HasSubstr("material.nu"), HasSubstr("0.3"), HasSubstr("out of range"),
                    HasSubstr("[0, 0.25)")));
  EXPECT_THAT(error_of([&] { (void)m.real("E", Bounds::open(0.0, 1e6)); }),
              AllOf(HasSubstr("material.E"), HasSubstr("= 10000000 "), HasSubstr("(0, 1000000)")));
  EXPECT_THAT(error_of([&] { (void)m.table("yield").real("cohesion", Bounds::positive()); }),
              AllOf(HasSubstr("material.yield.cohesion"), HasSubstr("= 0"), HasSubstr("(0, inf)")));
  EXPECT_THAT(error_of([&] { (void)c.real("ratio", Bounds::closed(-1.0, 1.0)); }),
              AllOf(HasSubstr("'ratio'"), HasSubstr("1.5"), HasSubstr("[-1, 1]")));
  EXPECT_THAT(error_of([&] { (void)c.integer("count", 0, 5); }),
              AllOf(HasSubstr("'count'"), HasSubstr("= 7"), HasSubstr("[0, 5]")));
  EXPECT_THAT(error_of([&] { (void)c.integer("count", 8, 10); }), HasSubstr("[8, 10]"));
  EXPECT_THAT(error_of([&] { (void)c.reals("spacings", Bounds::closed(0.0, 1.0)); }),
              AllOf(HasSubstr("'spacings'"), HasSubstr("element 2"), HasSubstr("[0, 1]")));
  // The value is shown with all its digits: 0.5000001 is not rounded to 0.5 (which would look in range).
  const auto c2 = Config::parse("nu = 0.5000001\nE = 12345678.9\n", "test.toml");
  EXPECT_THAT(error_of([&] { (void)c2.real("nu", Bounds::half_open(0.0, 0.5)); }),
              AllOf(HasSubstr("= 0.5000001 "), HasSubstr("[0, 0.5)")));
  EXPECT_THAT(error_of([&] { (void)c2.real("E", Bounds::closed(0.0, 1e7)); }), HasSubstr("= 12345678.9 "));
  // A NaN is out of any range, also the default one.
  EXPECT_THAT(error_of([&] { (void)c.real("not_a_number"); }),
              AllOf(HasSubstr("'not_a_number'"), HasSubstr("nan"), HasSubstr("out of range")));
  // The ends of a closed range are in it; of an open range they are not.
  EXPECT_NO_THROW((void)c.integer("count", 7, 7));
  EXPECT_NO_THROW((void)c.real("ratio", Bounds::closed(1.5, 1.5)));
  EXPECT_THAT(error_of([&] { (void)c.real("ratio", Bounds::half_open(1.0, 1.5)); }), HasSubstr("[1, 1.5)"));
}

TEST(CaseFile, BoundsContainsAndDescribe) {
  EXPECT_TRUE(Bounds::closed(0, 1).contains(0.0));
  EXPECT_TRUE(Bounds::closed(0, 1).contains(1.0));
  EXPECT_FALSE(Bounds::open(0, 1).contains(0.0));
  EXPECT_FALSE(Bounds::open(0, 1).contains(1.0));
  EXPECT_TRUE(Bounds::open(0, 1).contains(0.5));
  EXPECT_TRUE(Bounds::half_open(0, 1).contains(0.0));
  EXPECT_FALSE(Bounds::half_open(0, 1).contains(1.0));
  EXPECT_FALSE(Bounds::positive().contains(0.0));
  EXPECT_TRUE(Bounds::positive().contains(1e-300));
  EXPECT_TRUE(Bounds::non_negative().contains(0.0));
  EXPECT_FALSE(Bounds::non_negative().contains(-1e-300));
  EXPECT_TRUE(Bounds::any().contains(-1e308));
  EXPECT_FALSE(Bounds::any().contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(Bounds::any().contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(Bounds::positive().describe(), "in (0, inf)");
  EXPECT_EQ(Bounds::any().describe(), "in (-inf, inf)");
  EXPECT_EQ(Bounds::non_negative().describe(), "in [0, inf)");
  EXPECT_EQ(Bounds::closed(1, 2).describe(), "in [1, 2]");
  EXPECT_EQ(Bounds::half_open(0, 0.5).describe(), "in [0, 0.5)");
  EXPECT_EQ(Bounds::open(-1, 2.5).describe(), "in (-1, 2.5)");
}

TEST(CaseFile, ChoiceListsTheChoices) {
  const auto c = Config::parse("kernel = \"gausian\"\n", "test.toml");
  EXPECT_THAT(error_of([&] {
                (void)c.choice("kernel", {"cubic_spline", "wendland_c2", "gaussian"});
              }),
              AllOf(HasSubstr("test.toml"), HasSubstr("'kernel'"), HasSubstr("\"gausian\""),
                    HasSubstr("cubic_spline, wendland_c2, gaussian")));
}

TEST(CaseFile, FailNamesTheKey) {
  const auto c = Config::parse(kText, "test.toml");
  const auto m = c.table("material");
  EXPECT_THAT(error_of([&] { m.fail("nu", "must be below E/1e6"); }),
              AllOf(HasSubstr("test.toml: key 'material.nu'"), HasSubstr("must be below E/1e6")));
  EXPECT_EQ(m.where("E"), "test.toml: key 'material.E'");
}

/// Reads everything in kText except the keys in `skip` (dotted full keys; a skipped table skips its contents).
void read_all_but(const Config& c, const std::vector<std::string>& skip) {
  auto want = [&](const std::string& k) { return std::find(skip.begin(), skip.end(), k) == skip.end(); };
  if (want("case")) (void)c.string("case");
  if (want("kernel")) (void)c.string("kernel");
  if (want("names")) (void)c.strings("names");
  if (want("dims")) (void)c.integer("dims");
  if (want("ratio")) (void)c.real("ratio");
  if (want("count")) (void)c.integer("count");
  if (want("enabled")) (void)c.boolean("enabled");
  if (want("spacings")) (void)c.reals("spacings");
  if (want("huge")) (void)c.real("huge");
  if (want("not_a_number")) (void)c.real_or("not_a_number", 0.0, Bounds::closed(-1.0, 1.0));
  if (want("material")) {
    const auto m = c.table("material");
    if (want("material.E")) (void)m.real("E");
    if (want("material.nu")) (void)m.real("nu");
    if (want("material.model")) (void)m.string("model");
    if (want("material.yield")) {
      const auto y = m.table("yield");
      if (want("material.yield.cohesion")) (void)y.real("cohesion");
      if (want("material.yield.phi_deg")) (void)y.integer("phi_deg");
    }
  }
  if (want("layers")) {
    const auto ls = c.tables("layers");
    for (std::size_t i = 0; i < ls.size(); ++i) {
      const std::string p = "layers[" + std::to_string(i) + "]";
      if (want(p + ".thickness") && ls[i].has("thickness")) (void)ls[i].real("thickness");
      if (want(p + ".name") && ls[i].has("name")) (void)ls[i].string("name");
    }
  }
}

TEST(CaseFile, CheckAllUsedPassesWhenEverythingIsRead) {
  const auto c = Config::parse(std::string(kText), "test.toml");
  // not_a_number fails its range check when read: test the rest, and mark it by a read that throws.
  read_all_but(c, {"not_a_number"});
  EXPECT_THAT(error_of([&] { c.check_all_used(); }),
              AllOf(HasSubstr("test.toml"), HasSubstr("unknown key not_a_number"), Not(HasSubstr("ratio"))));
  // A read that fails still marks the key: the user is told about the bad value, not about an unknown key.
  EXPECT_THROW((void)c.real("not_a_number"), CaseFileError);
  EXPECT_NO_THROW(c.check_all_used());
}

TEST(CaseFile, CheckAllUsedFindsMisspeltKeysInSubTablesAndArrays) {
  const std::string text = std::string(kText) +
                           "\n[[layers]]\nthikness = 3.0\nname = \"base\"\n"
                           "\n[solver]\ncfl = 0.2\n";  // a whole table nobody reads
  const auto c = Config::parse(text, "test.toml");
  read_all_but(c, {"not_a_number", "material.nu", "material.yield.phi_deg"});
  (void)c.has("not_a_number");  // has() alone does not count as a read
  const std::string msg = error_of([&] { c.check_all_used(); });
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml"), HasSubstr("unknown keys"), HasSubstr("material.nu"),
                         HasSubstr("material.yield.phi_deg"), HasSubstr("layers[2].thikness"), HasSubstr("solver"),
                         HasSubstr("not_a_number")));
  // Keys that were read are not listed; an unread table is named once, not key by key.
  EXPECT_THAT(msg, Not(HasSubstr("material.E")));
  EXPECT_THAT(msg, Not(HasSubstr("material.model")));
  EXPECT_THAT(msg, Not(HasSubstr("layers[0]")));
  EXPECT_THAT(msg, Not(HasSubstr("layers[2].name")));
  EXPECT_THAT(msg, Not(HasSubstr("solver.cfl")));
  EXPECT_THAT(msg, Not(HasSubstr("ratio")));

  // check_all_used of a sub-table looks only inside it.
  const std::string sub = error_of([&] { c.table("material").check_all_used(); });
  EXPECT_THAT(sub, AllOf(HasSubstr("material.nu"), HasSubstr("material.yield.phi_deg"), Not(HasSubstr("solver")),
                         Not(HasSubstr("layers"))));
  const auto layers = c.tables("layers");
  ASSERT_EQ(layers.size(), 3u);
  EXPECT_NO_THROW(layers[0].check_all_used());
  EXPECT_THAT(error_of([&] { layers[2].check_all_used(); }),
              AllOf(HasSubstr("unknown key layers[2].thikness"), Not(HasSubstr("keys"))));
}

TEST(CaseFile, MarkAllUsed) {
  const std::string text = std::string(kText) + "\n[solver]\ncfl = 0.2\n[solver.output]\nevery = 10\n";
  const auto c = Config::parse(text, "test.toml");
  read_all_but(c, {"not_a_number", "material.yield.phi_deg"});
  EXPECT_THROW((void)c.real("not_a_number"), CaseFileError);  // a failed read marks the key too
  c.table("solver").mark_all_used();
  // solver and everything below it is now used; material.yield.phi_deg is still reported.
  EXPECT_THAT(error_of([&] { c.check_all_used(); }),
              AllOf(HasSubstr("material.yield.phi_deg"), Not(HasSubstr("solver"))));
  c.table("material").table("yield").mark_all_used();
  EXPECT_NO_THROW(c.check_all_used());

  // Marking the root marks everything, including arrays of tables.
  const auto d = Config::parse(text, "test.toml");
  d.mark_all_used();
  EXPECT_NO_THROW(d.check_all_used());
  // An array of tables that was never opened is reported by its name.
  const auto e = Config::parse("[[layers]]\nthickness = 1.0\n", "e.toml");
  EXPECT_THAT(error_of([&] { e.check_all_used(); }), AllOf(HasSubstr("e.toml"), HasSubstr("unknown key layers")));
  (void)e.tables("layers");
  EXPECT_THAT(error_of([&] { e.check_all_used(); }), HasSubstr("layers[0].thickness"));
}

TEST(CaseFile, SyntaxErrorNamesFileLineAndColumn) {
  const std::string bad = "a = 1\nb = 2\nc = [1, 2\nd = 4\n";
  const std::string msg = error_of([&] { (void)Config::parse(bad, "test.toml"); });
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:"), HasSubstr("TOML syntax error")));
  EXPECT_THAT(msg, ::testing::ContainsRegex("test\\.toml:[34]:[0-9]+: "));
  // The position is the one of the offending character: a bad value on line 2, column 5.
  EXPECT_THAT(error_of([&] { (void)Config::parse("x = 1\ny = @\n", "test.toml"); }), HasSubstr("test.toml:2:5:"));
  // A duplicate key is a syntax error too.
  EXPECT_THAT(error_of([&] { (void)Config::parse("x = 1\nx = 2\n", "dup.toml"); }), HasSubstr("dup.toml:2:"));
}

/// A file in the temporary folder, removed at the end of the test.
struct TempFile {
  std::filesystem::path path;
  TempFile(const std::string& name, const std::string& text)
      : path(std::filesystem::temp_directory_path() /
             ("sph_test_case_file_" + std::to_string(::getpid()) + "_" + name)) {
    std::ofstream(path) << text;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

TEST(CaseFile, LoadReadsAFile) {
  const TempFile f("good.toml", kText);
  const auto c = Config::load(f.path);
  EXPECT_EQ(c.source(), f.path.string());
  EXPECT_EQ(c.string("case"), "column");
  EXPECT_DOUBLE_EQ(c.table("material").real("E"), 1.0e7);
  // Messages name the real file.
  EXPECT_THAT(error_of([&] { (void)c.real("absent"); }), HasSubstr(f.path.string() + ": key 'absent'"));
}

TEST(CaseFile, LoadSyntaxErrorNamesTheFile) {
  const TempFile f("bad.toml", "a = 1\n\n[t]\nb = \"unterminated\n");
  const std::string msg = error_of([&] { (void)Config::load(f.path); });
  EXPECT_THAT(msg, AllOf(HasSubstr(f.path.string() + ":4:"), HasSubstr("TOML syntax error")));
}

TEST(CaseFile, LoadMissingFile) {
  const auto p = std::filesystem::temp_directory_path() / "sph_test_case_file_does_not_exist.toml";
  const std::string msg = error_of([&] { (void)Config::load(p); });
  EXPECT_THAT(msg, AllOf(HasSubstr(p.string()), HasSubstr("not found")));
}

}  // namespace
