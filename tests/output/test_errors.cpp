// Files that are not what they should be: each gives an OutputError naming
// the file and saying what is wrong, which the command line turns into exit
// code 2. HDF5 prints nothing to stderr on the way.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "output/checkpoint.hpp"
#include "output/output_error.hpp"
#include "output/run_file.hpp"
#include "output_test_support.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDirectory;

// The message of the OutputError that `body` throws, checking that it names
// `file` and that HDF5 printed nothing.
template <class Body>
std::string error_of(Body body, const fs::path& file) {
  ::testing::internal::CaptureStderr();
  std::string message;
  try {
    body();
    ADD_FAILURE() << "no OutputError was thrown";
  } catch (const OutputError& error) {
    message = error.what();
    EXPECT_EQ(error.path(), file);
  }
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << "HDF5 printed its error stack";
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  return message;
}

void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

// An HDF5 file as another program would write it: a dataset, no gouge
// attributes.
void write_foreign_hdf5(const fs::path& path) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t size = 4;
  const hid_t space = H5Screate_simple(1, &size, nullptr);
  const hid_t dataset =
      H5Dcreate2(file, "temperature", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double values[4] = {1, 2, 3, 4};
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(file);
}

TEST(OutputErrors, MissingRun) {
  ScratchDirectory scratch;
  const fs::path file = scratch.path() / "run.h5";
  expect_contains(error_of([&] { RunFile::open(scratch.path(), Access::read_only); }, file),
                  "does not exist");
}

TEST(OutputErrors, ForeignHdf5FileIsNotARun) {
  ScratchDirectory scratch;
  const fs::path file = scratch.path() / "run.h5";
  write_foreign_hdf5(file);
  const std::string message =
      error_of([&] { RunFile::open(scratch.path(), Access::append); }, file);
  expect_contains(message, "not a gouge run file");
  expect_contains(message, "'format'");
  expect_contains(error_of([&] { Checkpoint::open(file); }, file), "not a gouge checkpoint");
}

TEST(OutputErrors, CheckpointIsNotARunAndARunIsNotACheckpoint) {
  ScratchDirectory scratch;
  const fs::path checkpoint = scratch.path() / "run.h5";
  Checkpoint::create(checkpoint).close();
  expect_contains(error_of([&] { RunFile::open(scratch.path(), Access::read_only); }, checkpoint),
                  "is a 'gouge-checkpoint' file, not a gouge run file");
  const fs::path run_directory = scratch.path() / "run";
  RunFile::create(run_directory, RunFileSettings{}).close();
  expect_contains(
      error_of([&] { Checkpoint::open(run_directory / "run.h5"); }, run_directory / "run.h5"),
      "is a 'gouge-run' file, not a gouge checkpoint");
}

TEST(OutputErrors, NewerFormatVersionIsRefused) {
  ScratchDirectory scratch;
  const fs::path file = scratch.path() / "checkpoint.h5";
  Checkpoint::create(file).close();
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t attribute = H5Aopen(h5, "format_version", H5P_DEFAULT);
  const std::int64_t version = 99;
  H5Awrite(attribute, H5T_NATIVE_INT64, &version);
  H5Aclose(attribute);
  H5Fclose(h5);
  const std::string message = error_of([&] { Checkpoint::open(file); }, file);
  expect_contains(message, "version 99");
  expect_contains(message, "newer gouge");
}

TEST(OutputErrors, TruncatedFile) {
  ScratchDirectory scratch;
  const fs::path source = scratch.path() / "complete";
  {
    RunFile run = RunFile::create(source, RunFileSettings{});
    run.write_snapshot(testing::make_snapshot(2000, 3000, 1).view());
  }
  const fs::path damaged = scratch.path() / "damaged";
  fs::create_directories(damaged);
  const fs::path file = damaged / "run.h5";
  {
    std::ifstream in(source / "run.h5", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(file, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  const std::string message = error_of([&] { RunFile::open(damaged, Access::read_only); }, file);
  expect_contains(message, "truncated");
  const fs::path checkpoint = scratch.path() / "checkpoint.h5";
  {
    const std::vector<double> big(100000, 1.5);
    Checkpoint::write_atomically(checkpoint,
                                 [&](Checkpoint& c) { c.put("x", std::span<const double>(big)); });
    fs::resize_file(checkpoint, fs::file_size(checkpoint) - 1000);
  }
  expect_contains(error_of([&] { Checkpoint::open(checkpoint); }, checkpoint), "truncated");
}

TEST(OutputErrors, TextFileAndEmptyFileAreNotHdf5) {
  ScratchDirectory scratch;
  const fs::path file = scratch.path() / "run.h5";
  std::ofstream(file) << "[run]\nthis is TOML, not HDF5\n";
  expect_contains(error_of([&] { RunFile::open(scratch.path(), Access::read_only); }, file),
                  "not an HDF5 file");
  std::ofstream(file, std::ios::trunc).close();
  expect_contains(error_of([&] { Checkpoint::open(file); }, file), "empty");
}

TEST(OutputErrors, DirectoryInsteadOfAFile) {
  ScratchDirectory scratch;
  const fs::path file = scratch.path() / "run.h5";
  fs::create_directories(file);
  expect_contains(error_of([&] { RunFile::open(scratch.path(), Access::read_only); }, file),
                  "is a directory");
}

TEST(OutputErrors, RunWithAMissingSeriesColumnIsDamaged) {
  ScratchDirectory scratch;
  RunFile::create(scratch.path(), RunFileSettings{}).close();
  const fs::path file = scratch.path() / "run.h5";
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(h5, "/series/friction", H5P_DEFAULT);
  H5Fclose(h5);
  const std::string message =
      error_of([&] { RunFile::open(scratch.path(), Access::read_only); }, file);
  expect_contains(message, "friction");
  expect_contains(message, "damaged");
}

TEST(OutputErrors, RunOpenForWritingInAnotherProcessIsLocked) {
  // HDF5 locks a file its writer has open; another process (ParaView, h5py,
  // a second gouge) is refused, and the message says how to read it anyway.
  ScratchDirectory scratch;
  int opened[2];
  int done[2];
  ASSERT_EQ(::pipe(opened), 0);
  ASSERT_EQ(::pipe(done), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
    char byte = 1;
    if (::write(opened[1], &byte, 1) != 1) ::_exit(3);
    if (::read(done[0], &byte, 1) != 1) ::_exit(3);
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(opened[0], &byte, 1), 1);
  const fs::path file = scratch.path() / "run.h5";
  const std::string message =
      error_of([&] { RunFile::open(scratch.path(), Access::read_only); }, file);
  expect_contains(message, "locked by another process");
  expect_contains(message, "HDF5_USE_FILE_LOCKING=FALSE");
  ASSERT_EQ(::write(done[1], &byte, 1), 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  for (const int descriptor : {opened[0], opened[1], done[0], done[1]})
    ::close(descriptor);
}

TEST(OutputErrors, ErrorKeepsPathAndProblemApart) {
  const OutputError error("/runs/a/run.h5", "is truncated");
  EXPECT_EQ(std::string(error.what()), "/runs/a/run.h5: is truncated");
  EXPECT_EQ(error.problem(), "is truncated");
  EXPECT_EQ(error.path(), fs::path("/runs/a/run.h5"));
}

}  // namespace
}  // namespace gouge::output
