// Checked output files: commit/rename, nothing left behind without commit, a full disk
// (/dev/full) as an error naming the file, append cut back, the GPEIO_TEST_FULL_DISK hook, and
// the core writers that go through OutputFile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/tum.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// PATH.partial as a symlink to /dev/full: an OutputFile for PATH then writes to a full disk.
void fullDiskAt(const std::string& path) { fs::create_symlink("/dev/full", path + ".partial"); }

/// Runs fn, requires an OutputError for `path` with ENOSPC whose message names both.
void expectDiskFull(const std::function<void()>& fn, const std::string& path) {
  try {
    fn();
    ADD_FAILURE() << "expected a full-disk error for " << path;
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.error(), ENOSPC);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
  }
}

TEST(OutputFile, CommitRenamesThePartialFileIntoPlace) {
  const std::string p = test::makeTempDir("out_commit") + "/a.txt";
  OutputFile f(p);
  f.write("hello ");
  f.stream() << 42 << '\n';
  EXPECT_FALSE(fs::exists(p)) << "the final name appears only at commit";
  EXPECT_TRUE(fs::exists(p + ".partial"));
  f.commit();
  EXPECT_EQ(slurp(p), "hello 42\n");
  EXPECT_FALSE(fs::exists(p + ".partial"));
}

TEST(OutputFile, AnUncommittedFileLeavesNoTraceAndTheOldFileUntouched) {
  const std::string p = test::makeTempDir("out_abandon") + "/a.txt";
  writeTextFile(p, "old\n");
  {
    OutputFile f(p);
    f.write("new, but never committed\n");
  }
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_FALSE(fs::exists(p + ".partial"));
}

TEST(OutputFile, CreateModeRefusesAnExistingFile) {
  const std::string p = test::makeTempDir("out_create") + "/a.txt";
  writeTextFile(p, "mine\n", OutputFile::Mode::Create);
  EXPECT_THROW(OutputFile(p, OutputFile::Mode::Create), std::runtime_error);
  EXPECT_EQ(slurp(p), "mine\n");
}

TEST(OutputFile, AFullDiskIsAnErrorNamingTheFileAndTheCause) {
  const std::string p = test::makeTempDir("out_full") + "/big.txt";
  fullDiskAt(p);
  expectDiskFull([&] { writeTextFile(p, std::string(200000, 'x')); }, p);
  EXPECT_FALSE(fs::exists(p));
  // a small file fails at commit (the buffered bytes reach the disk there)
  const std::string q = test::makeTempDir("out_full_small") + "/small.txt";
  fullDiskAt(q);
  expectDiskFull([&] { writeTextFile(q, "1 2 3\n"); }, q);
  EXPECT_FALSE(fs::exists(q));
}

TEST(OutputFile, FormattedOutputOnAFullDiskThrowsTheSameError) {
  const std::string p = test::makeTempDir("out_full_stream") + "/s.txt";
  fullDiskAt(p);
  expectDiskFull(
      [&] {
        OutputFile f(p);
        for (int i = 0; i < 100000; ++i) f.stream() << i << ' ' << 0.5 * i << '\n';
        f.commit();
      },
      p);
}

TEST(OutputFile, AppendAddsAtTheEndAndAnUnfinishedAppendIsCutBack) {
  const std::string p = test::makeTempDir("out_append") + "/rows.jsonl";
  writeTextFile(p, "{\"a\":1}\n");
  {
    OutputFile f(p, OutputFile::Mode::Append);
    f.write("{\"b\":2}\n");
    f.commit();
  }
  EXPECT_EQ(slurp(p), "{\"a\":1}\n{\"b\":2}\n");
  {
    OutputFile f(p, OutputFile::Mode::Append);
    f.write(std::string(100000, 'x'));  // reaches the file, then the append is abandoned
  }
  EXPECT_EQ(slurp(p), "{\"a\":1}\n{\"b\":2}\n");
}

TEST(OutputFile, TheFullDiskHookFailsOnlyTheNamedFiles) {
  const std::string d = test::makeTempDir("out_hook");
  writeTextFile(d + "/rows.jsonl", "{}\n");
  ASSERT_EQ(::setenv("GPEIO_TEST_FULL_DISK", "x.txt,rows.jsonl", 1), 0);
  expectDiskFull([&] { writeTextFile(d + "/x.txt", "data\n"); }, d + "/x.txt");
  expectDiskFull(
      [&] {
        OutputFile f(d + "/rows.jsonl", OutputFile::Mode::Append);
        f.write("{\"c\":3}\n");
        f.commit();
      },
      d + "/rows.jsonl");
  writeTextFile(d + "/y.txt", "other files are written\n");
  ::unsetenv("GPEIO_TEST_FULL_DISK");
  EXPECT_FALSE(fs::exists(d + "/x.txt"));
  EXPECT_EQ(slurp(d + "/rows.jsonl"), "{}\n");
  EXPECT_EQ(slurp(d + "/y.txt"), "other files are written\n");
}

TEST(OutputFile, CommitDirectoryReplacesAnOldFolderWhole) {
  const std::string d = test::makeTempDir("out_dir");
  const std::string out = d + "/run", part = d + "/run.partial";
  fs::create_directories(part);
  writeTextFile(part + "/first.txt", "1\n");
  commitDirectory(part, out);  // no folder yet: a rename
  EXPECT_EQ(slurp(out + "/first.txt"), "1\n");
  fs::create_directories(part);
  writeTextFile(part + "/second.txt", "2\n");
  commitDirectory(part, out);  // the old folder is replaced as a whole, not merged into
  EXPECT_EQ(slurp(out + "/second.txt"), "2\n");
  EXPECT_FALSE(fs::exists(out + "/first.txt"));
  EXPECT_FALSE(fs::exists(part));
}

TEST(CoreWriters, WriteTumOnAFullDiskThrowsNamingTheFile) {
  const std::string p = test::makeTempDir("out_tum") + "/trajectory.txt";
  fullDiskAt(p);
  std::vector<StampedPose> poses(3);
  for (int k = 0; k < 3; ++k) poses[k].t_ns = 1000 * k;
  expectDiskFull([&] { writeTum(p, poses); }, p);
  EXPECT_FALSE(fs::exists(p));
}

TEST(CoreWriters, EventWriterOnAFullDiskThrowsNamingTheFile) {
  const std::string p = test::makeTempDir("out_events") + "/events.txt";
  fullDiskAt(p);
  std::vector<Event> ev(10);
  for (int k = 0; k < 10; ++k) ev[k] = Event{1000 * k, 1, 2, 1};
  expectDiskFull([&] { writeEvents(p, ev); }, p);
  EXPECT_FALSE(fs::exists(p));
}

}  // namespace
}  // namespace gpeio::io
