// bearing_capacity_sand's case file: a tier whose runs leave out the checked one (psi = phi with small-deformation
// kinematics) is refused at setup with the key named, so that no tier can report the case without its check.
#include "case.hpp"
#include "runner.hpp"

#include <sph/io/case_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

using ::testing::HasSubstr;

std::string case_text() {
  const auto file =
      std::filesystem::path(SPH_SOURCE_DIR) / "verification" / "cases" / "bearing_capacity_sand" / "case.toml";
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << "cannot read " << file;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Sets the case up for the quick tier with its `runs = [...]` line replaced by `runs`; returns the error, if any.
std::string setup_error(const std::string& runs) {
  std::string text = case_text();
  const auto at = text.find("runs = [0, 1]");
  EXPECT_NE(at, std::string::npos) << "the quick tier's runs line has changed; update this test";
  if (at == std::string::npos) return "no runs line";
  text.replace(at, std::string("runs = [0, 1]").size(), "runs = " + runs);
  const auto config = sph::io::Config::parse(text, "sand_variant.toml");
  const auto tier = config.table("tiers").table("quick");
  auto c = sph::verify::find_case("bearing_capacity_sand").make();
  try {
    c->setup(config, tier, sph::verify::RunContext{});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BearingCapacitySandCase, TheCaseFileAsCommittedSetsUp) { EXPECT_EQ(setup_error("[0, 1]"), ""); }

TEST(BearingCapacitySandCase, ATierWithoutTheCheckedRunIsRefusedWithTheKeyNamed) {
  const std::string e = setup_error("[1, 2]");  // psi = 0 and the large-deformation psi = phi run only
  EXPECT_THAT(e, HasSubstr("sand_variant.toml"));
  EXPECT_THAT(e, HasSubstr("tiers.quick.runs"));
  EXPECT_THAT(e, HasSubstr("small_deformation"));
}

}  // namespace
