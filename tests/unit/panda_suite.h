#pragma once
// A gtest fixture whose tests share one Panda (panda_fixture::panda(),
// loaded once per process), for test_qp.cpp and test_proximity.cpp.
#include <gtest/gtest.h>

#include "panda_fixture.h"

namespace vsnet::test {

class PandaSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    static const RobotModel model = panda_fixture::panda();
    model_ = &model;
  }
  inline static const RobotModel* model_ = nullptr;
};

}  // namespace vsnet::test
