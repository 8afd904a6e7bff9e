// status_test.cc: every Status has a distinct, non-empty name.
#include "hal/status.h"

#include <cstring>
#include <gtest/gtest.h>
#include <set>
#include <string>

namespace {

TEST(Status, EveryCodeHasADistinctName) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(fw::Status::kNotReady); ++i) {
    const char* name = fw::StatusName(static_cast<fw::Status>(i));
    ASSERT_NE(name, nullptr);
    EXPECT_GT(std::strlen(name), 0u);
    EXPECT_STRNE(name, "unknown_status") << "code " << i;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(fw::Status::kNotReady) + 1);
}

TEST(Status, KnownNames) {
  EXPECT_STREQ(fw::StatusName(fw::Status::kOk), "ok");
  EXPECT_STREQ(fw::StatusName(fw::Status::kInfeasible), "infeasible");
  EXPECT_STREQ(fw::StatusName(static_cast<fw::Status>(200)), "unknown_status");
  EXPECT_TRUE(fw::Ok(fw::Status::kOk));
  EXPECT_FALSE(fw::Ok(fw::Status::kTimeout));
}

}  // namespace
