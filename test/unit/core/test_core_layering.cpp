// The core is laid out by subsystem (docs/architecture.md), and dependencies run one way: a subsystem includes
// only subsystems below it; the leaf folders (bebop, visualization, learning) are included by nothing else in the core.
// This test reads every core file's includes and fails on one that points the wrong way.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace
{
/// The layers, lowest first (docs/architecture.md). A subsystem may include its own and lower layers.
const std::map<std::string, int>& layers()
{
  static const std::map<std::string, int> rank = {
      {"common", 0},     {"map", 1},      {"motion", 2},     {"localization", 3}, {"roadmap", 4},       {"mission", 5},
      {"estimation", 6}, {"planning", 7}, {"evaluation", 8}, {"bebop", 9},        {"visualization", 9}, {"learning", 9},
  };
  return rank;
}

bool isLeaf(const std::string& subsystem)
{
  return subsystem == "bebop" || subsystem == "visualization" || subsystem == "learning";
}

/// Empty when `from` may include `to`, otherwise why not.
std::string layeringViolation(const std::string& from, const std::string& to)
{
  const auto f = layers().find(from);
  const auto t = layers().find(to);
  if (f == layers().end())
  {
    return "'" + from + "' is not a subsystem of docs/architecture.md";
  }
  if (t == layers().end())
  {
    return "'" + to + "' is not a subsystem of docs/architecture.md";
  }
  if (from == to)
  {
    return {};
  }
  if (isLeaf(to))
  {
    return "'" + to + "' is a leaf: nothing else in the core includes it";
  }
  if (t->second > f->second)
  {
    return "'" + from + "' (layer " + std::to_string(f->second) + ") must not include '" + to + "' (layer " +
           std::to_string(t->second) + ")";
  }
  return {};
}

struct CoreFile
{
  std::filesystem::path path;
  std::string subsystem;  ///< the folder under core/ ("" when the file lies at core/ itself)
};

std::vector<CoreFile> coreFiles()
{
  std::vector<CoreFile> files;
  for (const char* dir : {"include/uav_mdp_nav/core", "src/core"})
  {
    const std::filesystem::path root = std::filesystem::path(UAV_SOURCE_DIR) / dir;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root))
    {
      if (!entry.is_regular_file())
      {
        continue;
      }
      const std::filesystem::path relative = std::filesystem::relative(entry.path(), root);
      files.push_back({entry.path(), relative.has_parent_path() ? relative.begin()->string() : std::string()});
    }
  }
  return files;
}
}  // namespace

TEST(CoreLayering, RuleAcceptsDownwardAndRejectsUpwardIncludes)
{
  EXPECT_EQ(layeringViolation("motion", "common"), "");
  EXPECT_EQ(layeringViolation("estimation", "mission"), "");
  EXPECT_EQ(layeringViolation("planning", "planning"), "");
  EXPECT_NE(layeringViolation("common", "motion"), "");
  EXPECT_NE(layeringViolation("motion", "estimation"), "");  // e.g. closed_loop.h including the estimator
  EXPECT_NE(layeringViolation("evaluation", "visualization"), "");
  EXPECT_NE(layeringViolation("motion", "somewhere"), "");
}

TEST(CoreLayering, EveryFileLiesInASubsystemFolder)
{
  int files = 0;
  for (const CoreFile& file : coreFiles())
  {
    ++files;
    EXPECT_TRUE(layers().count(file.subsystem)) << file.path << " is not inside a subsystem folder of the core";
  }
  EXPECT_GT(files, 80);
}

TEST(CoreLayering, IncludesPointDownTheLayers)
{
  const std::regex core_include(R"(#\s*include\s*"uav_mdp_nav/core/([a-z_]+)/[a-z_0-9]+\.h")");
  const std::regex flat_include(R"(#\s*include\s*"uav_mdp_nav/core/[a-z_0-9]+\.h")");
  int includes = 0;
  for (const CoreFile& file : coreFiles())
  {
    std::ifstream in(file.path);
    std::string line;
    int line_number = 0;
    while (std::getline(in, line))
    {
      ++line_number;
      EXPECT_FALSE(std::regex_search(line, flat_include)) << file.path << ":" << line_number << ": " << line;
      std::smatch match;
      if (std::regex_search(line, match, core_include))
      {
        ++includes;
        const std::string why = layeringViolation(file.subsystem, match[1]);
        EXPECT_EQ(why, "") << file.path << ":" << line_number << ": " << line;
      }
    }
  }
  EXPECT_GT(includes, 100);
}
