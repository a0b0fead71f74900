// Pose and covariance file readers/writers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <random>

#include "eval_test_utils.h"
#include "gpeio/core/io/tum.h"
#include "gpeio/eval/trajectory_io.h"
#include "test_support.h"

namespace gpeio::eval {
namespace {

std::string writeText(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expectThrowMentioning(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    FAIL() << "expected an exception mentioning '" << needle << "'";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(PoseFile, TumRoundTripIsNanosecondExact) {
  const std::string dir = test::makeTempDir("eval_tum");
  auto traj = testing::makeTrajectory(2.0, 37.0, 1403715273262142123LL);
  const std::string path = dir + "/traj_est.txt";
  io::writeTum(path, traj);
  EXPECT_EQ(detectPoseFileFormat(path), PoseFileFormat::Tum);
  const auto back = readPoseFile(path);
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t k = 0; k < traj.size(); ++k) {
    EXPECT_EQ(back[k].t_ns, traj[k].t_ns);
    EXPECT_LT((back[k].T_w_b.translation() - traj[k].T_w_b.translation()).norm(), 1e-12);
    EXPECT_LT(back[k].T_w_b.quat().angularDistance(traj[k].T_w_b.quat()), 1e-12);
  }
}

TEST(PoseFile, EurocCsvIsWFirst) {
  const std::string dir = test::makeTempDir("eval_euroc") + "/state_groundtruth_estimate0";
  std::filesystem::create_directories(dir);
  const std::string path = writeText(dir, "data.csv",
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x, "
      "b_w_RS_S_y, b_w_RS_S_z, b_a_RS_S_x, b_a_RS_S_y, b_a_RS_S_z\n"
      "1403715524907143168,0.5,2.0,0.9,0.5,0.5,-0.5,0.5,0.1,0,0,0,0,0,0,0,0\r\n"
      "1403715524912143104,0.6,2.0,0.9,1.0,0.0,0.0,0.0,0.1,0,0,0,0,0,0,0,0\r\n");
  EXPECT_EQ(detectPoseFileFormat(path), PoseFileFormat::Euroc);
  const auto v = readPoseFile(path);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].t_ns, 1403715524907143168LL);
  const auto& q = v[0].T_w_b.quat();
  EXPECT_DOUBLE_EQ(q.w(), 0.5);
  EXPECT_DOUBLE_EQ(q.z(), 0.5);
  EXPECT_DOUBLE_EQ(q.y(), -0.5);
  EXPECT_DOUBLE_EQ(v[1].T_w_b.translation().x(), 0.6);
}

TEST(PoseFile, SimulatorGroundTruthFullAndCsv) {
  const std::string dir = test::makeTempDir("eval_ns");
  const std::string path = writeText(dir, "groundtruth_full.txt",
      "# t_ns px py pz qx qy qz qw vx vy vz wx wy wz bax bay baz bgx bgy bgz\n"
      "0 1 2 3 0 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "1000000 1 2 3.5 0 0 1 0 0.5 -1 0.25 2 0 -3 0 0 0 0 0 0\n");
  EXPECT_EQ(detectPoseFileFormat(path), PoseFileFormat::GroundTruthFull);
  const auto v = readPoseFile(path);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1].t_ns, 1000000);
  EXPECT_DOUBLE_EQ(v[1].T_w_b.quat().z(), 1.0);
  EXPECT_DOUBLE_EQ(v[1].T_w_b.translation().z(), 3.5);
  // The same file as ground truth keeps its velocities (for the Hermite association).
  const GroundTruthTrajectory g = readGroundTruthFile(path);
  ASSERT_EQ(g.poses.size(), 2u);
  ASSERT_EQ(g.rates.size(), 2u);
  ASSERT_NE(g.ratesOrNull(), nullptr);
  EXPECT_EQ(g.rates[1].v_w, Vec3(0.5, -1, 0.25));
  EXPECT_EQ(g.rates[1].omega_b, Vec3(2, 0, -3));
  EXPECT_EQ(g.poses[1].T_w_b.translation(), v[1].T_w_b.translation());
  const std::string csv = writeText(dir, "traj.csv",
      "# timestamp, x, y, z, qx, qy, qz, qw\n0,1,2,3,0,0,0,1\n5000000,1,2,4,0,1,0,0\n");
  EXPECT_EQ(detectPoseFileFormat(csv), PoseFileFormat::Csv);
  const auto c = readPoseFile(csv);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].t_ns, 5000000);
  EXPECT_DOUBLE_EQ(c[1].T_w_b.quat().y(), 1.0);
  const GroundTruthTrajectory gc = readGroundTruthFile(csv);  // a format without velocities
  EXPECT_EQ(gc.poses.size(), 2u);
  EXPECT_TRUE(gc.rates.empty());
  EXPECT_EQ(gc.ratesOrNull(), nullptr);
}

TEST(PoseFile, ErrorsNameFileAndLine) {
  const std::string dir = test::makeTempDir("eval_bad");
  const auto cols = writeText(dir, "cols.txt", "# c\n0.0 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0\n");
  expectThrowMentioning([&] { readPoseFile(cols, PoseFileFormat::Tum); }, "cols.txt:3");
  const auto order = writeText(dir, "order.txt", "0.2 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0 1\n");
  expectThrowMentioning([&] { readPoseFile(order); }, "order.txt:2");
  const auto quat = writeText(dir, "quat.txt", "0.1 1 2 3 0 0 0 2\n");
  expectThrowMentioning([&] { readPoseFile(quat); }, "quat.txt:1");
  const auto num = writeText(dir, "num.txt", "0.1 1 2 x 0 0 0 1\n");
  expectThrowMentioning([&] { readPoseFile(num); }, "num.txt:1");
  const auto imu = writeText(dir, "imu_like.txt", "0.1 1 2 3 4 5 6\n");
  expectThrowMentioning([&] { readPoseFile(imu); }, "not a pose trajectory");
  expectThrowMentioning([&] { readPoseFile(dir + "/missing.txt"); }, "missing.txt");
  EXPECT_THROW(parsePoseFileFormat("kitti"), std::runtime_error);
  EXPECT_EQ(parsePoseFileFormat(toString(PoseFileFormat::GroundTruthFull)),
            PoseFileFormat::GroundTruthFull);
}

TEST(CovarianceFile, AFullDiskIsAnErrorNamingTheFile) {
  const std::string path = test::makeTempDir("eval_cov_full") + "/covariance.txt";
  std::filesystem::create_symlink("/dev/full", path + ".partial");  // where the bytes go first
  std::vector<StampedCovariance> covs(3);
  for (int k = 0; k < 3; ++k) covs[k] = {1000 + k, Mat6::Identity()};
  try {
    writeCovarianceFile(path, covs);
    ADD_FAILURE() << "a full disk must be an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CovarianceFile, RoundTripAndFormat) {
  const std::string dir = test::makeTempDir("eval_cov");
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<StampedCovariance> covs(5);
  for (int k = 0; k < 5; ++k) {
    Mat6 A;
    for (int i = 0; i < 36; ++i) A(i) = n01(rng);
    covs[k].t_ns = 1000 + 7 * k;
    covs[k].P = A * A.transpose() + Mat6::Identity();
  }
  const std::string path = dir + "/cov.txt";
  writeCovarianceFile(path, covs);
  EXPECT_THROW(writeCovarianceFile(path, covs), std::runtime_error);  // no silent overwrite
  std::ifstream in(path);
  std::string first, line;
  std::getline(in, first);
  EXPECT_EQ(first, "# gpeio pose covariance v1");
  while (std::getline(in, line) && line[0] == '#') {}
  std::istringstream ls(line);
  int n_tok = 0;
  std::string tok;
  while (ls >> tok) ++n_tok;
  EXPECT_EQ(n_tok, 22);
  const auto back = readCovarianceFile(path);
  ASSERT_EQ(back.size(), covs.size());
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(back[k].t_ns, covs[k].t_ns);
    EXPECT_LT((back[k].P - covs[k].P).norm(), 1e-14 * covs[k].P.norm());
  }
  // Upper-triangle order: the 2nd value is P(0,1), the 7th is P(1,1).
  const auto order = writeText(dir, "order.txt",
      "5 1 0.5 0 0 0 0 2 0 0 0 0 3 0 0 0 4 0 0 5 0 6\n");
  const auto c = readCovarianceFile(order);
  EXPECT_DOUBLE_EQ(c[0].P(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(c[0].P(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(c[0].P(1, 1), 2.0);
  EXPECT_DOUBLE_EQ(c[0].P(5, 5), 6.0);
  const auto short_line = writeText(dir, "short.txt", "5 1 0 0 0 0 0 2 0 0 0 0 3 0 0 0 4 0 0 5 0\n");
  expectThrowMentioning([&] { readCovarianceFile(short_line); }, "short.txt:1");
  const auto neg = writeText(dir, "neg.txt", "5 1 0 0 0 0 0 -2 0 0 0 0 3 0 0 0 4 0 0 5 0 6\n");
  expectThrowMentioning([&] { readCovarianceFile(neg); }, "neg.txt:1");
}

TEST(PoseFile, ReadsTheSharedRealGroundTruthFiles) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string euroc =
      test::sharedDataPath("euroc/V1_02_medium/mav0/state_groundtruth_estimate0/data.csv");
  EXPECT_EQ(detectPoseFileFormat(euroc), PoseFileFormat::Euroc);
  const auto e = readPoseFile(euroc);
  // Count data lines independently.
  std::ifstream in(euroc);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#';
  EXPECT_EQ(e.size(), n);
  EXPECT_EQ(e.front().t_ns, 1403715524907143168LL);
  EXPECT_NEAR(e.front().T_w_b.quat().w(), 0.161996, 1e-5);  // w first in EuRoC
  EXPECT_NEAR(toSeconds(e.back().t_ns - e.front().t_ns), 83.5, 0.5);

  const std::string poster = test::sharedDataPath("ecd/trajectories/poster_6dof.csv");
  EXPECT_EQ(detectPoseFileFormat(poster), PoseFileFormat::Csv);
  const auto p = readPoseFile(poster);
  EXPECT_EQ(p[0].t_ns, 0);
  EXPECT_EQ(p[1].t_ns, 4999161);
  EXPECT_NEAR(p[0].T_w_b.quat().w(), -0.48685248398779, 1e-12);
}

}  // namespace
}  // namespace gpeio::eval
