#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
namespace
{
TEST(RobotParams, DefaultsAreValid)
{
  EXPECT_NO_THROW(RobotParams().validate());
}

TEST(RobotParams, GeometryUsesTheHalfAxle)
{
  RobotParams params;
  params.wheel_separation = 0.4;
  EXPECT_NEAR(params.geometry().half_axle, 0.2, 1e-15);
  EXPECT_NEAR(params.geometry().wheel_radius, params.wheel_radius, 1e-15);
}

TEST(RobotParams, RejectsNonPositiveWheelRadius)
{
  RobotParams params;
  params.wheel_radius = 0.0;
  expectRejected(params, "wheel_radius");
  params.wheel_radius = -0.05;
  expectRejected(params, "wheel_radius");
}

TEST(RobotParams, RejectsNonPositiveWheelSeparation)
{
  RobotParams params;
  params.wheel_separation = -0.3;
  expectRejected(params, "wheel_separation");
}

TEST(RobotParams, RejectsNonFiniteValues)
{
  RobotParams params;
  params.max_linear_speed = std::numeric_limits<double>::quiet_NaN();
  expectRejected(params, "max_linear_speed");
  params = RobotParams();
  params.max_wheel_speed = std::numeric_limits<double>::infinity();
  expectRejected(params, "max_wheel_speed");
}

TEST(RobotParams, RejectsARadiusThatDoesNotEncloseTheWheels)
{
  RobotParams params;
  params.robot_radius = 0.1;  // the wheels sit 0.15 m from the centre
  expectRejected(params, "robot_radius");
}

TEST(RequirePositive, MessageNamesTheRule)
{
  try
  {
    requirePositive("kp", -1.0);
    FAIL();
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("kp = -1"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("> 0"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(requireNonNegative("ki", 0.0));
  EXPECT_THROW(requireNonNegative("ki", -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
