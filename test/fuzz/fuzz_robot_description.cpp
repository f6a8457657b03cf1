// Fuzz harness: reading robot.yaml (loadRobotParamsYaml) and the URDF (readUrdfWheelLayout,
// readUrdfJointPose, checkUrdfMatchesParams). Input: the first byte picks the reader (even:
// robot.yaml, odd: URDF), the rest is the document.
// Checks, besides the sanitizers: each reader returns or throws std::invalid_argument, and
// robot parameters it returns pass RobotParams::validate().
#include <console_bridge/console.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/io/robot_description.h"
#include "fuzz_files.h"

using namespace diff_drive_nav;

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  // urdfdom reports every parse error on the console: millions of lines while fuzzing.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 1)
    return 0;
  const std::string document(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 2 == 0)
  {
    const std::string path = fuzz::writeScratchFile(
        "robot.yaml", reinterpret_cast<const std::uint8_t*>(document.data()), document.size());
    RobotParams params;
    try
    {
      params = loadRobotParamsYaml(path);
    }
    catch (const std::invalid_argument&)
    {
      return 0;
    }
    try
    {
      params.validate();
    }
    catch (const std::invalid_argument&)
    {
      std::abort();  // loadRobotParamsYaml returned parameters that are not valid
    }
    return 0;
  }
  try
  {
    readUrdfWheelLayout(document);
  }
  catch (const std::invalid_argument&)
  {
  }
  try
  {
    readUrdfJointPose(document, "laser_joint");
  }
  catch (const std::invalid_argument&)
  {
  }
  try
  {
    checkUrdfMatchesParams(document, RobotParams());
  }
  catch (const std::invalid_argument&)
  {
  }
  return 0;
}
