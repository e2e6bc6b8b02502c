#include "umDecimate.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

TEST(Decimate, Placeholder) { SUCCEED(); }
