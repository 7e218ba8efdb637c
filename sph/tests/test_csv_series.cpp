// CSV time series: full-precision round trip, row checks, per-row flush, and restart truncation.
#include <sph/io/csv_series.hpp>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using sph::io::CsvSeries;
using sph::io::IoError;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class Csv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("sph_csv_{}_{}", ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError thrown";
  return {};
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST_F(Csv, ValuesReadBackBitIdentical) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      -0.0,
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::max(),
                                      -std::numeric_limits<double>::infinity(),
                                      6.02214076e23,
                                      std::nextafter(1.0, 2.0)};
  {
    CsvSeries s(dir_ / "a.csv", {"time", "value"}, {"source: test", "units: s, Pa"});
    for (std::size_t i = 0; i < values.size(); ++i) s.append({static_cast<double>(i), values[i]});
    s.append({99.0, std::numeric_limits<double>::quiet_NaN()});
  }
  const std::string text = read_text(dir_ / "a.csv");
  EXPECT_EQ(text.rfind("# source: test\n# units: s, Pa\ntime,value\n0,0.10000000000000001\n", 0), 0u) << text;
  const auto t = sph::io::read_csv(dir_ / "a.csv");
  EXPECT_THAT(t.names, ElementsAre("time", "value"));
  ASSERT_EQ(t.rows(), values.size() + 1);
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_TRUE(same_bits(t.column("value")[i], values[i])) << i;
  EXPECT_TRUE(std::isnan(t.column("value").back()));
  EXPECT_EQ(t.column("time")[3], 3.0);
}

TEST_F(Csv, WrongColumnCountThrowsAndWritesNothing) {
  CsvSeries s(dir_ / "a.csv", {"time", "u", "p"});
  s.append({0.0, 1.0, 2.0});
  const std::string msg = error_of([&] { s.append({1.0, 2.0}); });
  EXPECT_THAT(msg, HasSubstr((dir_ / "a.csv").string()));
  EXPECT_THAT(msg, HasSubstr("2 values"));
  EXPECT_THAT(msg, HasSubstr("3 columns (time,u,p)"));
  EXPECT_THAT(error_of([&] { s.append({}); }), HasSubstr("0 values"));
  EXPECT_EQ(read_text(dir_ / "a.csv"), "time,u,p\n0,1,2\n");
}

TEST_F(Csv, EveryRowIsOnDiskAtOnce) {
  CsvSeries s(dir_ / "a.csv", {"time", "e"});
  s.append({0.5, 1.5});
  EXPECT_EQ(sph::io::read_csv(dir_ / "a.csv").rows(), 1u);  // read while the series is still open
  s.append({1.0, 2.5});
  EXPECT_EQ(sph::io::read_csv(dir_ / "a.csv").column("e").back(), 2.5);
}

TEST_F(Csv, BadColumnNamesAreRejected) {
  const fs::path p = dir_ / "a.csv";
  EXPECT_THAT(error_of([&] { CsvSeries(p, {}); }), HasSubstr("at least one column"));
  EXPECT_THAT(error_of([&] { CsvSeries(p, {"time", "a,b"}); }), HasSubstr("'a,b'"));
  EXPECT_THAT(error_of([&] { CsvSeries(p, {"time", ""}); }), HasSubstr("non-empty"));
  EXPECT_THAT(error_of([&] { CsvSeries(p, {"#time"}); }), HasSubstr("'#time'"));
  EXPECT_THAT(error_of([&] { CsvSeries(p, {"time", "u", "time"}); }), HasSubstr("used twice"));
  EXPECT_THAT(error_of([&] { CsvSeries(p, {"time"}, {"two\nlines"}); }), HasSubstr("single line"));
  EXPECT_THAT(error_of([&] { CsvSeries(dir_ / "no" / "a.csv", {"time"}); }), HasSubstr("cannot create"));
}

TEST_F(Csv, ReopenForRestartDropsRowsAfterTheRestartTime) {
  const fs::path p = dir_ / "a.csv";
  {
    CsvSeries s(p, {"time", "u"}, {"provenance line"});
    for (int i = 0; i <= 10; ++i) s.append({0.1 * i, 10.0 * i});
  }
  const double restart_time = 0.1 * 5;  // exactly the value written in row 5 (bit-identical round trip)
  {
    auto s = CsvSeries::reopen(p, {"time", "u"}, restart_time);
    EXPECT_EQ(sph::io::read_csv(p).rows(), 6u);
    for (int i = 6; i <= 7; ++i) s.append({0.1 * i, -1.0 * i});
  }
  const auto t = sph::io::read_csv(p);
  ASSERT_EQ(t.rows(), 8u);
  EXPECT_EQ(t.column("u")[5], 50.0);
  EXPECT_EQ(t.column("u")[6], -6.0);
  EXPECT_EQ(t.column("time")[7], 0.1 * 7);
  EXPECT_EQ(read_text(p).rfind("# provenance line\ntime,u\n", 0), 0u);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));

  // Restarting before the first row keeps the header only.
  CsvSeries::reopen(p, {"time", "u"}, -1.0);
  EXPECT_EQ(sph::io::read_csv(p).rows(), 0u);
}

TEST_F(Csv, ReopenDropsATornLastRow) {
  const fs::path p = dir_ / "a.csv";
  std::ofstream(p) << "time,u\n0,1\n1,2\n2,3";  // the last write was cut short by a crash
  CsvSeries::reopen(p, {"time", "u"}, 10.0).append({2.0, 4.0});
  EXPECT_EQ(read_text(p), "time,u\n0,1\n1,2\n2,4\n");
}

TEST_F(Csv, ReopenChecksTheFile) {
  const fs::path p = dir_ / "a.csv";
  EXPECT_THAT(error_of([&] { CsvSeries::reopen(p, {"time"}, 0.0); }), HasSubstr("does not exist"));
  { CsvSeries s(p, {"time", "u"}); }
  const std::string msg = error_of([&] { CsvSeries::reopen(p, {"time", "v"}, 0.0); });
  EXPECT_THAT(msg, HasSubstr("'time,u'"));
  EXPECT_THAT(msg, HasSubstr("'time,v'"));
  std::ofstream(p) << "# only a comment\n";
  EXPECT_THAT(error_of([&] { CsvSeries::reopen(p, {"time"}, 0.0); }), HasSubstr("no header"));
}

TEST_F(Csv, ReaderSkipsCommentsAndNamesBadLines) {
  const fs::path p = dir_ / "r.csv";
  std::ofstream(p) << "# source: Bui et al. 2008, Fig. 5\n\ntime, q\n0, 1.5\n# a comment between rows\n1,+2e3\r\n";
  const auto t = sph::io::read_csv(p);
  EXPECT_THAT(t.names, ElementsAre("time", "q"));
  EXPECT_THAT(t.column("q"), ElementsAre(1.5, 2000.0));
  EXPECT_THAT(error_of([&] { (void)t.column("z"); }), HasSubstr("columns: time, q"));

  std::ofstream(p) << "time,q\n0,1\n1\n";
  EXPECT_THAT(error_of([&] { sph::io::read_csv(p); }), HasSubstr("line 3: 1 fields, the header has 2"));
  std::ofstream(p) << "time,q\n0,abc\n";
  EXPECT_THAT(error_of([&] { sph::io::read_csv(p); }), HasSubstr("line 2: field 2 ('abc') is not a number"));
  std::ofstream(p) << "time,q\n0,\n";
  EXPECT_THAT(error_of([&] { sph::io::read_csv(p); }), HasSubstr("line 2"));
  EXPECT_THAT(error_of([&] { sph::io::read_csv(dir_ / "none.csv"); }), HasSubstr("does not exist"));
}

}  // namespace
