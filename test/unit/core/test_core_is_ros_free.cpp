// The core library must build without ROS (docs/style.md 1). ROS headers sit in /usr/include on Debian, so a stray
// #include would compile: this test reads every core file and fails on any ROS include.
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

TEST(CoreIsRosFree, NoRosIncludesInCoreSources)
{
  const std::regex ros_include(
      R"(#\s*include\s*[<"](ros/|tf2_ros/|tf2_geometry_msgs/|[a-z_]+_msgs/|cv_bridge/|image_transport/|actionlib/|rosbag/))");
  int files = 0;
  for (const char* dir : {"/include/uav_mdp_nav/core", "/src/core"})
  {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(UAV_SOURCE_DIR) + dir))
    {
      if (!entry.is_regular_file())
      {
        continue;
      }
      std::ifstream in(entry.path());
      std::string line;
      int line_number = 0;
      while (std::getline(in, line))
      {
        ++line_number;
        EXPECT_FALSE(std::regex_search(line, ros_include)) << entry.path() << ":" << line_number << ": " << line;
      }
      ++files;
    }
  }
  EXPECT_GT(files, 5);
}
