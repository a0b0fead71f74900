// Input files of gpeio::eval: stamped pose trajectories (ground truth and estimates), read
// through the gpeio::io readers, and the per-pose covariance file defined here.
// Every reader throws std::runtime_error (io::ParseError) naming "file:line" on bad input.
//
// Pose file formats (PoseFileFormat; all hold T_w_b):
//   Tum             t_s px py pz qx qy qz qw        TUM / evo / rpg estimates, ECD groundtruth.txt
//   Csv             t_ns,x,y,z,qx,qy,qz,qw          ESIM / rpg CSV (ECD trajectories/*.csv)
//   Euroc           EuRoC state_groundtruth_estimate0/data.csv (t_ns, p, q w-first, v, biases)
//   GroundTruthFull simulator groundtruth_full.txt (t_ns p q v omega b_a b_g)
//   Bag             ROS1 bag: the geometry_msgs/PoseStamped topic, else the nav_msgs/Odometry
//                   one (io::RosbagReader; name the topic with "FILE.bag:/topic" when several)
//   Auto            decided by io::detectFormat (file name first, then the header / column count)
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gpeio/core/types.h"
#include "gpeio/eval/association.h"

namespace gpeio::eval {

enum class PoseFileFormat { Auto, Tum, Csv, Euroc, GroundTruthFull, Bag };

/// "auto" | "tum" | "csv" | "euroc" | "full" | "bag" (throws std::runtime_error otherwise).
PoseFileFormat parsePoseFileFormat(const std::string& name);
const char* toString(PoseFileFormat f);

/// The pose format Auto resolves to; throws if the file is not a pose trajectory.
PoseFileFormat detectPoseFileFormat(const std::string& path);

/// Reads T_w_b poses, strictly increasing in time.
std::vector<StampedPose> readPoseFile(const std::string& path,
                                      PoseFileFormat format = PoseFileFormat::Auto);

/// A ground-truth trajectory and the sample rates its format carries: GroundTruthFull holds
/// v_w and omega_b (rates has one entry per pose); the other formats hold none (rates empty;
/// EuRoC's velocity alone does not define a rotation interpolant).
struct GroundTruthTrajectory {
  std::vector<StampedPose> poses;
  std::vector<PoseRate> rates;
  const std::vector<PoseRate>* ratesOrNull() const { return rates.empty() ? nullptr : &rates; }
};
GroundTruthTrajectory readGroundTruthFile(const std::string& path,
                                          PoseFileFormat format = PoseFileFormat::Auto);

/// 6x6 covariance of the right perturbation xi = [rho; phi] of T_w_b at t_ns
/// (T_true = T_est * Exp(xi), xi ~ N(0, P)).
struct StampedCovariance {
  Timestamp t_ns = 0;
  Mat6 P = Mat6::Identity();
};

/// Covariance file "gpeio pose covariance v1": optional '#' lines (the writer emits
/// "# gpeio pose covariance v1" first), then one line per estimate time, space separated:
///   t_ns P00 P01 P02 P03 P04 P05 P11 P12 P13 P14 P15 P22 P23 P24 P25 P33 P34 P35 P44 P45 P55
/// i.e. t_ns (integer ns, equal to the estimate's pose stamp) followed by the 21
/// upper-triangular entries of P, row by row, in [rho; phi] order. Times strictly increasing;
/// diagonal entries must be > 0. Positive definiteness is checked when NEES is computed.
std::vector<StampedCovariance> readCovarianceFile(const std::string& path);
/// Refuses to replace an existing file unless overwrite.
void writeCovarianceFile(const std::string& path, const std::vector<StampedCovariance>& covs,
                         bool overwrite = false);

/// "FILE.bag:/topic" -> {FILE.bag, /topic}; any other path -> {path, ""}.
std::pair<std::string, std::string> bagPathAndTopic(const std::string& path);

/// The frame a trajectory's poses are of: the body (IMU) or the camera.
enum class PoseFrame { Body, Camera };
/// "body" | "camera" (throws std::runtime_error naming `what` otherwise).
PoseFrame parsePoseFrame(const std::string& name, const std::string& what);
const char* toString(PoseFrame f);

/// Poses T_w_x re-expressed in frame y: T_w_y = T_w_x T_x_y (e.g. T_x_y = T_b_c: body ->
/// camera poses; T_c_b: camera -> body).
std::vector<StampedPose> changePoseFrame(const std::vector<StampedPose>& poses, const SE3d& T_x_y);
/// The covariances of the right perturbation carried along: P_y = Ad(T_x_y^-1) P_x Ad(.)^T.
std::vector<StampedCovariance> changeCovarianceFrame(const std::vector<StampedCovariance>& covs,
                                                     const SE3d& T_x_y);

}  // namespace gpeio::eval
