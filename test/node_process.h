/// \file
/// A node started by a test as a child process, e.g. to restart a node of the launch file: a
/// node registering under the same __name makes the master shut the running one down. The
/// executable's path comes from CMake ($<TARGET_FILE:...>): rosrun's search of the package
/// folder is ambiguous when build trees sit inside it. And nodePid(), the process of a node of
/// the launch file (to stop or kill it).
#pragma once

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpc.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace diff_drive_nav
{
class NodeProcess
{
public:
  /// Starts argv[0] with the arguments (ROS remappings such as __name:=x included). With an
  /// output_file, the node's stdout and stderr go to that file (created or emptied), so that a
  /// test can read what it logged from its very first line: a /rosout subscription connects
  /// only after the node has advertised, and misses what it logs before.
  explicit NodeProcess(const std::vector<std::string>& argv, const std::string& output_file = "")
  {
    std::vector<char*> args;
    for (const std::string& arg : argv)
      args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!output_file.empty())
    {
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_file.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    }
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0)
      pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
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

  /// What is in `path` so far (empty when it does not exist yet), e.g. a node's output_file.
  static std::string readFile(const std::string& path)
  {
    std::ifstream file(path);
    return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }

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
