// atomic_replace: the path holds the old file or the new one, never a mix,
// and no temporary is left behind whatever the writer does.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "output/atomic_replace.hpp"
#include "output/output_error.hpp"
#include "output_test_support.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDirectory;

std::string contents_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AtomicReplace, NewFileReplacesTheOld) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "state.bin";
  write_file_atomically(path, "old");
  EXPECT_EQ(contents_of(path), "old");
  write_file_atomically(path, std::string("new\0with zero", 13));
  EXPECT_EQ(contents_of(path), std::string("new\0with zero", 13));
  EXPECT_FALSE(fs::exists(temporary_path(path)));
}

TEST(AtomicReplace, WriterThatThrowsLeavesTheOldFileAndNoTemporary) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "state.bin";
  write_file_atomically(path, "old and complete");
  EXPECT_THROW(atomic_replace(path,
                              [](const fs::path& temporary) {
                                std::ofstream(temporary) << "half of the new";
                                throw std::runtime_error("writer failed");
                              }),
               std::runtime_error);
  EXPECT_EQ(contents_of(path), "old and complete");
  EXPECT_FALSE(fs::exists(temporary_path(path)));
}

TEST(AtomicReplace, WriterThatCreatesNothingIsAnError) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "state.bin";
  write_file_atomically(path, "old");
  EXPECT_THROW(atomic_replace(path, [](const fs::path&) {}), OutputError);
  EXPECT_EQ(contents_of(path), "old");
}

TEST(AtomicReplace, StaleTemporaryFromACrashIsReplaced) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "state.bin";
  std::ofstream(temporary_path(path)) << "left by a killed run";
  write_file_atomically(path, "fresh");
  EXPECT_EQ(contents_of(path), "fresh");
  EXPECT_FALSE(fs::exists(temporary_path(path)));
}

TEST(AtomicReplace, MissingDirectoryIsAnErrorNamingThePath) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "no" / "such" / "state.bin";
  try {
    write_file_atomically(path, "x");
    FAIL() << "writing into a missing directory must fail";
  } catch (const OutputError& error) {
    EXPECT_NE(std::string(error.what()).find("state.bin"), std::string::npos) << error.what();
  }
}

TEST(AtomicReplace, RelativePathInTheWorkingDirectory) {
  ScratchDirectory scratch;
  const fs::path previous = fs::current_path();
  fs::current_path(scratch.path());
  write_file_atomically("plain.txt", "here");
  fs::current_path(previous);
  EXPECT_EQ(contents_of(scratch.path() / "plain.txt"), "here");
}

}  // namespace
}  // namespace gouge::output
