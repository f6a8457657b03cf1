// rostest: robot_state_publisher, started by description.launch, publishes the wheel links at
// the offsets the URDF gives them.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/transform_listener.h>

#include <string>

namespace
{
constexpr double kWaitSeconds = 20.0;

/// Waits (bounded) for a transform and returns it; fails the test on timeout.
geometry_msgs::TransformStamped waitForTransform(tf2_ros::Buffer& buffer, const std::string& target,
                                                 const std::string& source)
{
  std::string error;
  if (!buffer.canTransform(target, source, ros::Time(0), ros::Duration(kWaitSeconds), &error))
  {
    ADD_FAILURE() << "no transform " << target << " -> " << source << " within " << kWaitSeconds
                  << " s: " << error;
    return {};
  }
  return buffer.lookupTransform(target, source, ros::Time(0));
}

/// Wheel joint angle the test publishes [rad]; the wheel link must show it as a pitch.
constexpr double kLeftWheelAngle = 0.7;

/// Publishes the wheel joint states (a motor driver's job in the full system) until destroyed.
class WheelJointStatePublisher
{
public:
  WheelJointStatePublisher()
  {
    publisher_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    timer_ = nh_.createTimer(ros::Duration(0.05), [this](const ros::TimerEvent&) { publish(); });
  }

private:
  void publish()
  {
    sensor_msgs::JointState state;
    state.header.stamp = ros::Time::now();
    state.name = {"left_wheel_joint", "right_wheel_joint"};
    state.position = {kLeftWheelAngle, 0.0};
    publisher_.publish(state);
  }

  ros::NodeHandle nh_;
  ros::Publisher publisher_;
  ros::Timer timer_;
};

TEST(DescriptionLaunch, LeftWheelSitsAtTheUrdfOffset)
{
  WheelJointStatePublisher joint_states;
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const geometry_msgs::TransformStamped left =
      waitForTransform(buffer, "base_link", "left_wheel_link");
  EXPECT_NEAR(left.transform.translation.x, 0.0, 1e-9);
  EXPECT_NEAR(left.transform.translation.y, 0.15, 1e-9);
  EXPECT_NEAR(left.transform.translation.z, 0.0, 1e-9);
  // The joint turns about +y: the published angle appears as the link's pitch.
  const auto& q = left.transform.rotation;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
  EXPECT_NEAR(pitch, kLeftWheelAngle, 1e-6);
}

TEST(DescriptionLaunch, CasterIsBehindTheAxle)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const geometry_msgs::TransformStamped caster =
      waitForTransform(buffer, "base_link", "caster_link");
  EXPECT_NEAR(caster.transform.translation.x, -0.15, 1e-9);
  EXPECT_NEAR(caster.transform.translation.z, -0.025, 1e-9);
}

TEST(DescriptionLaunch, RobotDescriptionIsLoaded)
{
  ros::NodeHandle nh;
  std::string description;
  ASSERT_TRUE(nh.getParam("robot_description", description));
  EXPECT_NE(description.find("left_wheel_joint"), std::string::npos);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_description_tf");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);  // serves the tf listener and the joint-state timer
  spinner.start();
  return RUN_ALL_TESTS();
}
