/// \file
/// A node started by a test as a child process, e.g. to restart a node of the launch file: a
/// node registering under the same __name makes the master shut the running one down. The
/// executable's path comes from CMake ($<TARGET_FILE:...>): rosrun's search of the package
/// folder is ambiguous when build trees sit inside it. And nodePid(), the process of a node of
/// the launch file (to stop or kill it).
#pragma once

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpc.h>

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

/// The pid a node reports over its XML-RPC API (getPid), -1 when unknown.
inline int nodePid(const std::string& name)
{
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = name;
  if (!ros::master::execute("lookupNode", args, result, payload, false))
    return -1;
  std::string uri = static_cast<std::string>(payload);
  const std::size_t scheme = uri.find("://");
  const std::size_t colon = uri.rfind(':');
  const std::size_t slash = uri.find('/', colon);
  const std::string host = uri.substr(scheme + 3, colon - scheme - 3);
  const int port = std::stoi(uri.substr(colon + 1, slash - colon - 1));
  XmlRpc::XmlRpcClient client(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue request, response;
  request[0] = ros::this_node::getName();
  if (!client.execute("getPid", request, response) || response.size() < 3)
    return -1;
  return static_cast<int>(response[2]);
}

}  // namespace diff_drive_nav
