// Tests that fail or skip on purpose (tests/meta/skip_policy_test.py expects each verdict):
//   BrokenFixture.Runs    its SetUpTestSuite fails: must be reported Failed (CMake's discovery
//                         alone reports it Skipped and the run green)
//   UndeclaredSkip.Skips  GTEST_SKIP() not in the allow-list: Failed
//   DeclaredSkip.Skips    GTEST_SKIP() in this directory's allowed_skips.txt: Skipped
//   Healthy.Passes        Passed
#include "gtest/gtest.h"

namespace {

class BrokenFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { FAIL() << "this fixture's set-up fails on purpose"; }
};

TEST_F(BrokenFixture, Runs) { SUCCEED(); }

TEST(UndeclaredSkip, Skips) { GTEST_SKIP() << "a skip nobody declared"; }

TEST(DeclaredSkip, Skips) { GTEST_SKIP() << "a declared skip"; }

TEST(Healthy, Passes) { EXPECT_EQ(1 + 1, 2); }

}  // namespace
