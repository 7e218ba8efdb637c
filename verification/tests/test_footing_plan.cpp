// footing::plan_runs, which turns a tier's `runs`, `refinement` and optional `refine` into the footing cases' runs:
// by default the refinement levels are those of the tier's first run; `refine` names the [[check.run]] entries that
// get them instead, each of which must be one of the tier's runs; no run may be listed twice in either.
#include "footing.hpp"

#include <sph/io/case_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace sph::verify;

footing::RunPlan plan(const std::string& tier_keys, const std::vector<double>& values) {
  const auto config = sph::io::Config::parse("[tier]\n" + tier_keys, "plan.toml");
  return footing::plan_runs(config.table("tier"), values);
}

TEST(FootingPlan, RefinesTheFirstRunByDefault) {
  const auto p = plan("dx = 0.01\nruns = [2, 0]\nrefinement = [0.005, 0.0025]\n", {10.0, 20.0, 30.0});
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.index, (std::vector<std::size_t>{2, 0}));
  EXPECT_DOUBLE_EQ(p.runs[0].first, 30.0);
  EXPECT_DOUBLE_EQ(p.runs[0].second, 0.01);
  ASSERT_EQ(p.refinement.size(), 2u);
  EXPECT_EQ(p.refinement_index, (std::vector<std::size_t>{2, 2}));
  EXPECT_DOUBLE_EQ(p.refinement[0].first, 30.0);
  EXPECT_DOUBLE_EQ(p.refinement[0].second, 0.005);
  EXPECT_DOUBLE_EQ(p.refinement[1].second, 0.0025);
}

TEST(FootingPlan, RefinesEachListedRunInTurn) {
  const auto p =
      plan("dx = 0.01\nruns = [0, 1, 2]\nrefinement = [0.005, 0.0025]\nrefine = [0, 2]\n", {10.0, 20.0, 30.0});
  EXPECT_EQ(p.refinement_index, (std::vector<std::size_t>{0, 0, 2, 2}));
  ASSERT_EQ(p.refinement.size(), 4u);
  EXPECT_DOUBLE_EQ(p.refinement[1].first, 10.0);
  EXPECT_DOUBLE_EQ(p.refinement[1].second, 0.0025);
  EXPECT_DOUBLE_EQ(p.refinement[2].first, 30.0);
  EXPECT_DOUBLE_EQ(p.refinement[2].second, 0.005);
}

TEST(FootingPlan, RejectsBadRunListsAndACoarserLevel) {
  try {
    plan("dx = 0.01\nruns = [0]\nrefinement = [0.005]\nrefine = [1]\n", {10.0, 20.0});
    FAIL() << "a refined run that the tier does not run was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("refine"));
    EXPECT_THAT(e.what(), testing::HasSubstr("plan.toml"));
  }
  for (const auto* keys : {"dx = 0.01\nruns = [0, 1]\nrefinement = [0.005]\nrefine = [1, 1]\n",
                           "dx = 0.01\nruns = [0, 1]\nrefinement = [0.005]\nrefine = []\n"}) {
    try {
      plan(keys, {10.0, 20.0});
      FAIL() << "accepted: " << keys;
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr("refine"));
    }
  }
  try {
    plan("dx = 0.01\nruns = [0, 0]\n", {10.0});
    FAIL() << "a run listed twice was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("twice"));
  }
  try {
    plan("dx = 0.01\nruns = [0]\nrefinement = [0.02]\n", {10.0});
    FAIL() << "a refinement level coarser than dx was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("refinement"));
  }
}

}  // namespace
