// SINEW_ASSERT: an internal invariant checked in every build, reported as an exception that
// names where and what, never an abort.
#include <gtest/gtest.h>

#include <string>

#include "sinew/Assert.h"

TEST(Assert, AHoldingInvariantDoesNothing) {
    int evaluated = 0;
    EXPECT_NO_THROW(SINEW_ASSERT(++evaluated == 1, "counted once"));
    EXPECT_EQ(evaluated, 1);  // the condition is evaluated exactly once
}

TEST(Assert, ABrokenOneThrowsWithTheFileLineConditionAndMeaning) {
    const int line = __LINE__ + 2;
    try {
        SINEW_ASSERT(1 + 1 == 3, "arithmetic works");
        FAIL() << "no exception";
    } catch (const sinew::InternalError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("AssertTest.cpp:" + std::to_string(line) + ": "), std::string::npos)
            << what;
        EXPECT_NE(what.find("arithmetic works"), std::string::npos) << what;
        EXPECT_NE(what.find("1 + 1 == 3 does not hold"), std::string::npos) << what;
    }
}

TEST(Assert, ItIsALogicErrorSoEveryTopLevelHandlerCatchesIt) {
    EXPECT_THROW(SINEW_ASSERT(false, "never"), std::logic_error);
}
