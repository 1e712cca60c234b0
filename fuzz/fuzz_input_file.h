// The rule every parser's fuzz target holds the parser to: given any bytes as its input file, it returns, or it
// throws a std::exception whose message names the file (docs/fuzzing.md). Anything else — a crash, a sanitizer
// report, an exception of another type, an error that does not say which file, a hang past libFuzzer's -timeout —
// is a finding.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace uav_mdp_nav
{
namespace fuzz
{
/// A directory of this process's own (below TMPDIR), created on first use, where inputs are written as files.
inline const std::filesystem::path& scratchDirectory()
{
  static const std::filesystem::path dir = []
  {
    std::filesystem::path base = std::filesystem::temp_directory_path();
    std::string pattern = (base / "uav_mdp_nav_fuzz_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
    {
      std::perror("fuzz: mkdtemp");
      std::abort();
    }
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `size` bytes to <scratch>/<name> and returns the path.
inline std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size)
{
  const std::filesystem::path path = scratchDirectory() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out)
  {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

inline std::string writeInput(const std::string& name, const std::string& text)
{
  return writeInput(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

/// Runs `parse`; a std::exception must name `path` (its file name at least). Aborts, so libFuzzer keeps the input,
/// on an error that does not.
template <typename Parse>
void expectReturnsOrNamesTheFile(const std::string& path, Parse&& parse)
{
  try
  {
    parse();
  }
  catch (const std::exception& e)
  {
    const std::string message = e.what();
    if (message.find(std::filesystem::path(path).filename().string()) == std::string::npos)
    {
      std::fprintf(stderr, "fuzz: the error does not name the file %s: %s\n", path.c_str(), message.c_str());
      std::abort();
    }
  }
}

/// Runs `parse`; a std::exception must name one of `paths` (a file name at least). Aborts otherwise.
template <typename Parse>
void expectReturnsOrNamesAFile(const std::vector<std::string>& paths, Parse&& parse)
{
  try
  {
    parse();
  }
  catch (const std::exception& e)
  {
    const std::string message = e.what();
    for (const std::string& path : paths)
    {
      if (message.find(std::filesystem::path(path).filename().string()) != std::string::npos)
      {
        return;
      }
    }
    std::fprintf(stderr, "fuzz: the error names none of the %zu input files: %s\n", paths.size(), message.c_str());
    std::abort();
  }
}

/// The first `"key": "<16 hex digits>"` of a cache file's text, 0 when there is none: the fuzzed file is stored
/// under the key it claims, so that the loader gets past its key check.
inline std::uint64_t claimedCacheKey(const std::string& text)
{
  const std::string marker = "\"key\"";
  std::size_t at = text.find(marker);
  if (at == std::string::npos)
  {
    return 0;
  }
  at = text.find('"', text.find(':', at + marker.size()) + 1);
  if (at == std::string::npos || at + 17 > text.size())
  {
    return 0;
  }
  const std::string digits = text.substr(at + 1, 16);
  if (digits.find_first_not_of("0123456789abcdef") != std::string::npos)
  {
    return 0;
  }
  return std::stoull(digits, nullptr, 16);
}

}  // namespace fuzz
}  // namespace uav_mdp_nav
