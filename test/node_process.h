/// \file
/// A node started by a test as a child process, e.g. to restart a node of the launch file: a
/// node registering under the same __name makes the master shut the running one down. The
/// executable's path comes from CMake ($<TARGET_FILE:...>): rosrun's search of the package
/// folder is ambiguous when build trees sit inside it.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace diff_drive_nav
{
class NodeProcess
{
public:
  /// Starts argv[0] with the arguments (ROS remappings such as __name:=x included).
  explicit NodeProcess(const std::vector<std::string>& argv)
  {
    std::vector<char*> args;
    for (const std::string& arg : argv)
      args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0)
      pid_ = -1;
  }
  /// SIGINT (a clean ROS shutdown), SIGKILL after a bounded wait.
  ~NodeProcess()
  {
    if (pid_ <= 0)
      return;
    ::kill(pid_, SIGINT);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (::waitpid(pid_, nullptr, WNOHANG) == 0)
    {
      if (std::chrono::steady_clock::now() > deadline)
      {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  NodeProcess(const NodeProcess&) = delete;
  NodeProcess& operator=(const NodeProcess&) = delete;

  bool started() const { return pid_ > 0; }

private:
  pid_t pid_ = -1;
};

}  // namespace diff_drive_nav
