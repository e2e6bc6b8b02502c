#include "umNormalEstimation.h"
#include "umPoissonTestUtil.h"

#include <gtest/gtest.h>
