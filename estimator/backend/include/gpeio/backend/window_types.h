// Data held by the sliding window: knots (grid states), intervals between consecutive knots,
// landmarks and their observations. Parameter blocks live inside heap-allocated Knot and
// Landmark objects so their addresses stay valid while the window slides.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <memory_resource>
#include <vector>

#include "gpeio/core/types.h"

namespace gpeio::backend {

/// One grid state. vel holds v_w (3, GP-IMU) or the body twist varpi_b = [v_b; omega_b]
/// (6, CT-IMU); bias is [b_a; b_g].
struct Knot {
  std::int64_t index = 0;  ///< absolute knot number since the (re)start
  Timestamp t_ns = 0;
  std::array<double, 7> T{0, 0, 0, 0, 0, 0, 1};  ///< T_w_b: px py pz qx qy qz qw
  std::array<double, 6> vel{};
  std::array<double, 6> bias{};

  SE3d pose() const;
  void setPose(const SE3d& T_w_b);
  Vec3 b_a() const { return Vec3(bias[0], bias[1], bias[2]); }
  Vec3 b_g() const { return Vec3(bias[3], bias[4], bias[5]); }
};

/// Memory for the window's parameter blocks. Ceres orders parameter blocks inside a
/// linear-solver group by address, so the floating-point result of a solve depends on the
/// relative addresses of the blocks. Knots and landmarks are therefore allocated from this
/// arena (a pool over one fixed buffer, owned by the estimator), whose addresses relative to
/// its buffer follow from the sequence of allocations alone: the same input gives
/// bit-identical estimates. Only past `buffer_bytes` of live blocks does it fall back to the
/// global heap (and to address-dependent rounding).
class ParameterArena {
 public:
  explicit ParameterArena(std::size_t buffer_bytes = 32u << 20)
      : buffer_(new std::byte[buffer_bytes]),
        mono_(buffer_.get(), buffer_bytes, std::pmr::new_delete_resource()),
        pool_(&mono_) {}
  ParameterArena(const ParameterArena&) = delete;
  ParameterArena& operator=(const ParameterArena&) = delete;
  std::pmr::memory_resource* resource() { return &pool_; }

 private:
  std::unique_ptr<std::byte[]> buffer_;
  std::pmr::monotonic_buffer_resource mono_;
  std::pmr::unsynchronized_pool_resource pool_;
};

/// Deleter of a Knot allocated from a ParameterArena.
struct ArenaKnotDelete {
  std::pmr::memory_resource* res = nullptr;
  void operator()(Knot* k) const {
    k->~Knot();
    res->deallocate(k, sizeof(Knot), alignof(Knot));
  }
};
using KnotPtr = std::unique_ptr<Knot, ArenaKnotDelete>;
inline KnotPtr makeKnot(ParameterArena& arena) {
  void* mem = arena.resource()->allocate(sizeof(Knot), alignof(Knot));
  return KnotPtr(new (mem) Knot(), ArenaKnotDelete{arena.resource()});
}

/// A residual block to be added to the problem (cost owned by the problem once added).
struct FactorSpec {
  ceres::CostFunction* cost = nullptr;
  ceres::LossFunction* loss = nullptr;
  std::vector<double*> blocks;
};

/// Per-interval data a fusion model keeps (preintegration, GP solution, ...).
struct IntervalData {
  virtual ~IntervalData() = default;
};

/// The interval [a, b] between two consecutive knots.
struct Interval {
  std::int64_t index = 0;  ///< index of its first knot
  Timestamp t0_ns = 0, t1_ns = 0;
  std::unique_ptr<IntervalData> data;
  std::vector<ceres::ResidualBlockId> motion_factors;
  std::vector<FactorSpec> motion_specs;  ///< kept for marginalization (costs owned by problem)
};

struct Observation {
  Timestamp t_ns = 0;
  Eigen::Vector2d xn = Eigen::Vector2d::Zero();  ///< undistorted normalised coordinates
  /// Whitening of the residual relative to the isotropic f_mean / sigma_px scale: the lens
  /// distortion's pixel Jacobian at xn over f_mean (BackendConfig::whiten_distortion), else I.
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  std::int64_t interval = -1;                   ///< interval index it belongs to
  /// Observations of its landmark in its interval when its factor was made (itself included;
  /// CtImuConfig::interp_shared).
  int interval_count = 1;
  /// Its pixel variance over pixel_sigma^2 (BackendConfig::obs_corr_share; W carries
  /// 1 / sqrt of it): the outlier gate tests the error against pixel_sigma alone.
  double noise_scale = 1;
  ceres::ResidualBlockId residual = nullptr;    ///< null until it is in the problem
  FactorSpec spec;
  bool outlier = false;
};

struct Landmark {
  std::int64_t id = 0;          ///< internal key (a feature gets a new key after marginalization)
  std::int64_t feature_id = 0;  ///< the front-end's feature id
  /// Its parameter block: p_w (3), then, with BackendConfig::obs_offset_share > 0, the track's
  /// pixel offset over its life in the window (2, in pixel sigmas of the distorted image).
  std::array<double, 5> x{};
  FactorSpec offset_prior;                         ///< the offset's prior (with the offset)
  ceres::ResidualBlockId offset_residual = nullptr;  ///< null unless it is in the problem
  Vec3 p_w() const { return Vec3(x[0], x[1], x[2]); }
  bool triangulated = false;
  bool in_problem = false;
  int outliers = 0;
  std::vector<Observation> obs;  ///< time-ordered
};

using LandmarkMap = std::pmr::map<std::int64_t, Landmark>;

}  // namespace gpeio::backend
