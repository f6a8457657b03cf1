/// \file
/// The main() every node shares: init, construct the node class (which loads and validates its
/// parameters), spin; a bad parameter or input file ends the node with a fatal log naming it and
/// a non-zero exit status instead of a half-working node.
#pragma once

#include <ros/ros.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <exception>
#include <string>

#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
/// Blocks of at least this many bytes get pages of their own (mmap), returned to the system when
/// freed [bytes]: glibc's initial threshold, held fixed.
constexpr int kMmapThreshold = 128 * 1024;

/// Keeps large, short-lived blocks (a message of a few hundred kB built, serialized and freed at
/// every publication, e.g. the simulator's ~trail) out of the heap. By default glibc raises its
/// mmap threshold to the size of each such block once it is freed, so the next ones come from the
/// heap, where the small long-lived blocks allocated around them keep the memory from being
/// trimmed: the resident memory grew by steps of the largest message and never came back
/// (docs/robustness.md, "Soak and machine load"). Setting the threshold turns that adjustment
/// off.
inline void keepLargeBlocksOutOfTheHeap()
{
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
#endif
}

/// Runs Node(nh, private_nh) until shutdown.
/// \return 0 after a normal shutdown, 1 when the constructor threw
template <typename Node>
int runNode(int argc, char** argv, const std::string& default_name)
{
  keepLargeBlocksOutOfTheHeap();
  ros::init(argc, argv, default_name);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  try
  {
    Node node(nh, private_nh);
    ros::spin();
  }
  catch (const std::exception& error)
  {
    ROS_FATAL("%s: %s", nodeName(), error.what());
    return 1;
  }
  return 0;
}

}  // namespace diff_drive_nav
