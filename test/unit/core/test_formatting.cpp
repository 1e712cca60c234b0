// Formatting is automated (docs/style.md 12): every C++ file of the package must be as the committed .clang-format
// writes it. `clang-format -i FILE` fixes a failure.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

TEST(Formatting, EveryCppFileIsClangFormatted)
{
  if (std::system("command -v clang-format > /dev/null 2>&1") != 0)
  {
    GTEST_SKIP() << "clang-format is not installed (scripts/setup.sh installs it)";
  }
  int files = 0;
  for (const char* dir : {"include", "src", "test", "bench"})
  {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::filesystem::path(UAV_SOURCE_DIR) / dir))
    {
      const std::string ext = entry.path().extension().string();
      if (ext != ".cpp" && ext != ".h")
      {
        continue;
      }
      ++files;
      const std::string command =
          "clang-format --style=file --dry-run --Werror '" + entry.path().string() + "' > /dev/null 2>&1";
      EXPECT_EQ(std::system(command.c_str()), 0) << entry.path() << " is not clang-formatted";
    }
  }
  EXPECT_GT(files, 50);
}
