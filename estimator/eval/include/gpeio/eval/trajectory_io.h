// Input files of gpeio::eval: stamped pose trajectories (ground truth and estimates), read
// through the gpeio::io readers, and the per-pose covariance file defined here.
// Every reader throws std::runtime_error (io::ParseError) naming "file:line" on bad input.
//
// Pose file formats (PoseFileFormat; all hold T_w_b):
//   Tum             t_s px py pz qx qy qz qw        TUM / evo / rpg estimates, ECD groundtruth.txt
//   Csv             t_ns,x,y,z,qx,qy,qz,qw          ESIM / rpg CSV (ECD trajectories/*.csv)
//   Euroc           EuRoC state_groundtruth_estimate0/data.csv (t_ns, p, q w-first, v, biases)
//   GroundTruthFull simulator groundtruth_full.txt (t_ns p q v omega b_a b_g)
//   Auto            decided by io::detectFormat (file name first, then the header / column count)
#pragma once

#include <string>
#include <vector>

#include "gpeio/core/types.h"
#include "gpeio/eval/association.h"

namespace gpeio::eval {

enum class PoseFileFormat { Auto, Tum, Csv, Euroc, GroundTruthFull };

/// "auto" | "tum" | "csv" | "euroc" | "full" (throws std::runtime_error otherwise).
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

}  // namespace gpeio::eval
