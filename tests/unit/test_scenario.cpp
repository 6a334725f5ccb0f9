#include <gtest/gtest.h>
#include "vsnet/scenario/scenario.h"
TEST(Scenario, Placeholder) {}
