// Small SE(3) pose factors (autodiff) shared by the marginalization and first-estimate tests.
#pragma once

#include "gpeio/core/manifolds.h"

namespace gpeio::backend {

// SE(3) relative pose: r = Log(Z^-1 T_i^-1 T_j) / sigma
struct PoseRel {
  PoseRel(SE3d Z, double s) : Z_(Z), s_(s) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const SE3<T> E = Z_.cast<T>().inverse() * se3FromParams(a).inverse() * se3FromParams(b);
    const Vec6T<T> e = E.log();
    for (int k = 0; k < 6; ++k) r[k] = e[k] / T(s_);
    return true;
  }
  SE3d Z_;
  double s_;
};
struct PoseAbs {
  PoseAbs(SE3d Z, double s) : Z_(Z), s_(s) {}
  template <typename T>
  bool operator()(const T* a, T* r) const {
    const Vec6T<T> e = (Z_.cast<T>().inverse() * se3FromParams(a)).log();
    for (int k = 0; k < 6; ++k) r[k] = e[k] / T(s_);
    return true;
  }
  SE3d Z_;
  double s_;
};

}  // namespace gpeio::backend
