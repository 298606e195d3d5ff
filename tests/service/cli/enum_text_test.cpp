// How the CLI prints enum values: known values by their short name, values of a newer server
// (numbers this build's rhizo.v1 does not define) as their number, never past a name's end.
#include "client/cli/enum_text.hpp"

#include <gtest/gtest.h>

namespace rhizo::cli {
namespace {

TEST(EnumText, KnownValuesPrintTheirNameWithoutThePrefix) {
    EXPECT_EQ(stateText(v1::JOB_STATE_SUCCEEDED), "SUCCEEDED");
    EXPECT_EQ(stateText(v1::JOB_STATE_UNSPECIFIED), "UNSPECIFIED");
    EXPECT_EQ(kindText(v1::JOB_KIND_SHEAR), "SHEAR");
    EXPECT_EQ(kindText(v1::JOB_KIND_SWEEP), "SWEEP");
    EXPECT_EQ(enumText(v1::PREPARATION_METHOD_LAYERED_DEPOSITION, "PREPARATION_METHOD_"),
              "LAYERED_DEPOSITION");
}

TEST(EnumText, ValuesOfANewerServerPrintAsTheirNumber) {
    EXPECT_EQ(stateText(static_cast<v1::JobState>(6)), "6");
    EXPECT_EQ(stateText(static_cast<v1::JobState>(1000)), "1000");
    EXPECT_EQ(kindText(static_cast<v1::JobKind>(42)), "42");
    EXPECT_EQ(kindText(static_cast<v1::JobKind>(-3)), "-3");
}

TEST(EnumText, APrefixTheNameDoesNotHaveLeavesTheName) {
    EXPECT_EQ(enumText(v1::JOB_KIND_GROWTH, "JOB_STATE_"), "JOB_KIND_GROWTH");
    EXPECT_EQ(enumText(v1::JOB_KIND_GROWTH, ""), "JOB_KIND_GROWTH");
}

}  // namespace
}  // namespace rhizo::cli
