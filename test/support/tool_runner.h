#pragma once

// Runs one of the package's command-line tools as a user would, for the tool tests.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "temp_dir.h"

namespace uav_mdp_nav
{
namespace test
{
struct ToolRun
{
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs UAV_TOOL_DIR/tool with args (a shell command line) and collects its exit code, stdout and stderr.
inline ToolRun runTool(const std::string& tool, const std::string& args)
{
  const TempDir dir(tool + "_run");
  const std::string err_file = dir.file("stderr");
  const std::string command = std::string(UAV_TOOL_DIR) + "/" + tool + " " + args + " 2>" + err_file;
  ToolRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr)
  {
    return run;
  }
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
  {
    run.out.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  run.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  return run;
}

}  // namespace test
}  // namespace uav_mdp_nav
