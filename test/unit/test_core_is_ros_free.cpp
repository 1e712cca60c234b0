// Lint: the core library must build without ROS (STYLE.md rule 1). Fails if a core file includes a ROS header.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace
{
TEST(CoreIsRosFree, NoRosIncludesInCoreFiles)
{
  const std::regex ros_include(R"(#\s*include\s*[<"](ros|roscpp|nav_msgs|geometry_msgs|std_msgs|tf2_ros)/)");
  int files_checked = 0;
  for (const char* dir : {"include/uav_mdp_nav/core", "src/core"})
  {
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(UAV_SOURCE_DIR) / dir))
    {
      std::ifstream file(entry.path());
      std::stringstream text;
      text << file.rdbuf();
      EXPECT_FALSE(std::regex_search(text.str(), ros_include)) << entry.path();
      ++files_checked;
    }
  }
  EXPECT_GE(files_checked, 8);
}

}  // namespace
