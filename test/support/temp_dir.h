#pragma once

// Private temporary directories for tests: tests may run in parallel, so nothing uses a fixed name under /tmp.
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace uav_mdp_nav
{
namespace test
{
/// A fresh, empty directory under the system's temporary directory, named `<prefix>_XXXXXX` by mkdtemp (unique
/// across processes and instances), removed with its contents when this goes out of scope.
class TempDir
{
public:
  explicit TempDir(const std::string& prefix = "uav_mdp_nav_test")
  {
    const std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (::mkdtemp(name.data()) == nullptr)
    {
      throw std::runtime_error("TempDir: cannot create a directory like " + pattern);
    }
    path_ = name.data();
  }
  ~TempDir()
  {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The path of `name` inside this directory (nothing is created).
  std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
  std::filesystem::path path_;
};

/// An empty directory `name` inside this test process's private temporary directory (emptied when an earlier call
/// made it), removed with it when the process ends: for a test's cache or output files.
inline std::string freshTestDirectory(const std::string& name)
{
  static const TempDir root;
  const std::string dir = root.file(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace test
}  // namespace uav_mdp_nav
