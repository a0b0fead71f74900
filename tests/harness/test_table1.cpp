// gpeio::harness Table-I runner: where each sequence is looked for, in the order the datasets
// publish it (the runs themselves are tested end to end by test_table1.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gpeio/harness/table1.h"
#include "test_support.h"

namespace gpeio::harness {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "";
}

const Table1Sequence& sequence(const std::string& name) {
  for (const Table1Sequence& s : table1Sequences())
    if (s.name == name) return s;
  throw std::runtime_error(name);
}

TEST(Table1Sequences, AreThePapersEightInItsOrder) {
  ASSERT_EQ(table1Sequences().size(), 8u);
  EXPECT_EQ(table1Sequences().front().name, "dynamic_translation");
  EXPECT_EQ(table1Sequences()[5].name, "shapes_6dof");
  EXPECT_EQ(table1Sequences().back().name, "indoor_flying2");
  EXPECT_EQ(table1Sequences().back().dataset, "mvsec");
}

TEST(LocateSequence, PrefersTheEcdBagToItsTextFolder) {
  const fs::path d = test::makeTempDir("t1_bag_first");
  touch(d / "poster_6dof" / "events.txt");
  touch(d / "poster_6dof.bag");
  const SequenceLocation l = locateSequence(d.string(), sequence("poster_6dof"));
  ASSERT_TRUE(l.found);
  EXPECT_EQ(l.container, "bag");
  EXPECT_EQ(l.dataset_path, (d / "poster_6dof.bag").string());
  EXPECT_EQ(l.groundtruth_path, l.dataset_path);
}

TEST(LocateSequence, FindsTheTextFolderAsTheZipUnpacksIt) {
  const fs::path d = test::makeTempDir("t1_nested");
  touch(d / "boxes_6dof" / "boxes_6dof" / "events.txt");
  const SequenceLocation l = locateSequence(d.string(), sequence("boxes_6dof"));
  ASSERT_TRUE(l.found);
  EXPECT_EQ(l.container, "ecd-folder");
  EXPECT_EQ(l.dataset_path, (d / "boxes_6dof" / "boxes_6dof").string());
  // The real ECD folder's groundtruth.txt (the camera's pose; no simulator file beside it).
  EXPECT_EQ(l.groundtruth_path, (d / "boxes_6dof" / "boxes_6dof" / "groundtruth.txt").string());
}

TEST(LocateSequence, AsksToUnzipAZipAndListsWhatItLookedFor) {
  const fs::path d = test::makeTempDir("t1_zip");
  touch(d / "shapes_6dof.zip");
  const SequenceLocation l = locateSequence(d.string(), sequence("shapes_6dof"));
  EXPECT_FALSE(l.found);
  EXPECT_NE(l.problem.find("unzip it"), std::string::npos) << l.problem;
  const std::vector<std::string> want = {"shapes_6dof.bag", "shapes_6dof/events.txt",
                                         "shapes_6dof/shapes_6dof/events.txt", "shapes_6dof.zip"};
  EXPECT_EQ(l.looked_for, want);
}

TEST(LocateSequence, TakesTheMvsecHdf5PairBeforeTheBags) {
  const fs::path d = test::makeTempDir("t1_mvsec_h5");
  for (const char* f : {"indoor_flying1_data.hdf5", "indoor_flying1_gt.hdf5", "indoor_flying1_data.bag",
                        "indoor_flying1_gt.bag"})
    touch(d / f);
  const SequenceLocation l = locateSequence(d.string(), sequence("indoor_flying1"));
  ASSERT_TRUE(l.found);
  EXPECT_EQ(l.container, "mvsec-hdf5");
  EXPECT_EQ(l.groundtruth_path, (d / "indoor_flying1_gt.hdf5").string());
  EXPECT_TRUE(l.topics.empty());
}

TEST(LocateSequence, ReadsTheLeftCameraOfAnMvsecBagPair) {
  const fs::path d = test::makeTempDir("t1_mvsec_bag");
  touch(d / "indoor_flying2_data.bag");
  touch(d / "indoor_flying2_gt.bag");
  const SequenceLocation l = locateSequence(d.string(), sequence("indoor_flying2"));
  ASSERT_TRUE(l.found);
  EXPECT_EQ(l.container, "mvsec-bag");
  EXPECT_EQ(l.dataset_path, (d / "indoor_flying2_data.bag").string());
  EXPECT_EQ(l.groundtruth_path, (d / "indoor_flying2_gt.bag").string());
  // MVSEC's own topic names (daniilidis-group/mvsec, the data format page and mvsec_reader.py).
  const std::vector<std::string> topics = {"events=/davis/left/events", "imu=/davis/left/imu",
                                           "frames=/davis/left/image_raw",
                                           "camera_info=/davis/left/camera_info"};
  EXPECT_EQ(l.topics, topics);
  EXPECT_EQ(l.groundtruth_topic, "/davis/left/pose");
}

TEST(LocateSequence, NamesTheMissingHalfOfAnMvsecPair) {
  const fs::path d = test::makeTempDir("t1_mvsec_half");
  touch(d / "indoor_flying1_data.hdf5");
  const SequenceLocation l = locateSequence(d.string(), sequence("indoor_flying1"));
  EXPECT_FALSE(l.found);
  EXPECT_NE(l.problem.find("without indoor_flying1_gt.hdf5"), std::string::npos) << l.problem;
}

}  // namespace
}  // namespace gpeio::harness
