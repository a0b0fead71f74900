#include "gpeio/backend/marginalization.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <unordered_map>

#include "dense_cholesky.h"
#include "gpeio/core/manifolds.h"

namespace gpeio::backend {

namespace {
using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}

Eigen::MatrixXd blockPlusJacobian(const BlockSpec& spec, const double* x) {
  const int n = spec.tangentSize();
  RowMatX J(spec.ambient_size, n);
  switch (spec.kind) {
    case BlockKind::SE3:
      SE3Manifold().PlusJacobian(x, J.data());
      break;
    case BlockKind::SO3:
      SO3Manifold().PlusJacobian(x, J.data());
      break;
    case BlockKind::Euclidean:
      J.setIdentity();
      break;
  }
  return J;
}

Eigen::MatrixXd blockMinusJacobian(const BlockSpec& spec, const double* x) {
  switch (spec.kind) {
    case BlockKind::SE3:
      return se3MinusJacobian(x);
    case BlockKind::SO3:
      return so3MinusJacobian(x);
    case BlockKind::Euclidean:
      break;
  }
  return Eigen::MatrixXd::Identity(spec.ambient_size, spec.ambient_size);
}

void blockMinus(const BlockSpec& spec, const double* x, const double* x0, double* out,
                Eigen::MatrixXd* J_tangent) {
  switch (spec.kind) {
    case BlockKind::SE3: {
      const Vec6 d = (se3FromParams(x0).inverse() * se3FromParams(x)).log();
      Eigen::Map<Vec6> o(out);
      o = d;
      if (J_tangent) *J_tangent = SE3d::rightJacobianInverse(d);
      return;
    }
    case BlockKind::SO3: {
      const Vec3 d = (so3FromParams(x0).inverse() * so3FromParams(x)).log();
      Eigen::Map<Vec3> o(out);
      o = d;
      if (J_tangent) *J_tangent = SO3d::rightJacobianInverse(d);
      return;
    }
    case BlockKind::Euclidean:
      for (int i = 0; i < spec.ambient_size; ++i) out[i] = x[i] - x0[i];
      if (J_tangent) *J_tangent = Eigen::MatrixXd::Identity(spec.ambient_size, spec.ambient_size);
      return;
  }
}

MarginalizationPrior::MarginalizationPrior(std::vector<BlockSpec> blocks,
                                           std::vector<std::vector<double>> x0,
                                           Eigen::MatrixXd J, Eigen::VectorXd r0)
    : blocks_(std::move(blocks)), x0_(std::move(x0)), J_(std::move(J)), r0_(std::move(r0)) {
  int off = 0;
  for (const BlockSpec& b : blocks_) {
    offsets_.push_back(off);
    off += b.tangentSize();
    mutable_parameter_block_sizes()->push_back(b.ambient_size);
  }
  if (off != J_.cols() || J_.rows() != r0_.size())
    throw std::logic_error("MarginalizationPrior: inconsistent dimensions");
  set_num_residuals(static_cast<int>(J_.rows()));
  H_ = J_.transpose() * J_;
  b_ = J_.transpose() * r0_;
}

MarginalizationPrior::MarginalizationPrior(std::vector<BlockSpec> blocks,
                                           std::vector<std::vector<double>> x0,
                                           Eigen::MatrixXd J, Eigen::VectorXd r0,
                                           Eigen::MatrixXd H, Eigen::VectorXd b)
    : blocks_(std::move(blocks)), x0_(std::move(x0)), J_(std::move(J)), r0_(std::move(r0)),
      H_(std::move(H)), b_(std::move(b)) {
  int off = 0;
  for (const BlockSpec& bs : blocks_) {
    offsets_.push_back(off);
    off += bs.tangentSize();
    mutable_parameter_block_sizes()->push_back(bs.ambient_size);
  }
  if (off != J_.cols() || J_.rows() != r0_.size() || H_.rows() != off || H_.cols() != off ||
      b_.size() != off)
    throw std::logic_error("MarginalizationPrior: inconsistent dimensions");
  set_num_residuals(static_cast<int>(J_.rows()));
}

void MarginalizationPrior::linearize(Eigen::MatrixXd* H, Eigen::VectorXd* g) const {
  const int n = static_cast<int>(J_.cols());
  Eigen::VectorXd dx(n);
  std::vector<Eigen::MatrixXd> D(blocks_.size());
  for (size_t i = 0; i < blocks_.size(); ++i)
    blockMinus(blocks_[i], blocks_[i].ptr, x0_[i].data(), dx.data() + offsets_[i], &D[i]);
  Eigen::MatrixXd M = H_;
  Eigen::VectorXd v = H_ * dx + b_;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].kind == BlockKind::Euclidean) continue;  // D = I
    const int o = offsets_[i], k = blocks_[i].tangentSize();
    M.middleCols(o, k) = M.middleCols(o, k) * D[i];
  }
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].kind == BlockKind::Euclidean) continue;
    const int o = offsets_[i], k = blocks_[i].tangentSize();
    M.middleRows(o, k) = D[i].transpose() * M.middleRows(o, k);
    v.segment(o, k) = D[i].transpose() * v.segment(o, k);
  }
  *H = std::move(M);
  *g = std::move(v);
}

std::vector<double*> MarginalizationPrior::parameterBlocks() const {
  std::vector<double*> out;
  for (const BlockSpec& b : blocks_) out.push_back(b.ptr);
  return out;
}

bool MarginalizationPrior::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const int n_tan = static_cast<int>(J_.cols());
  Eigen::VectorXd dx(n_tan);
  std::vector<Eigen::MatrixXd> Jt(blocks_.size());
  for (size_t i = 0; i < blocks_.size(); ++i) {
    blockMinus(blocks_[i], parameters[i], x0_[i].data(), dx.data() + offsets_[i],
               jacobians ? &Jt[i] : nullptr);
  }
  Eigen::Map<Eigen::VectorXd> r(residuals, J_.rows());
  r = J_ * dx + r0_;
  if (!jacobians) return true;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (!jacobians[i]) continue;
    const int nt = blocks_[i].tangentSize();
    // Tangent Jacobian of the residual, then ambient form via the MinusJacobian.
    const Eigen::MatrixXd Jtan = J_.middleCols(offsets_[i], nt) * Jt[i];
    Eigen::Map<RowMatX> Ja(jacobians[i], J_.rows(), blocks_[i].ambient_size);
    Ja = Jtan * blockMinusJacobian(blocks_[i], parameters[i]);
  }
  return true;
}

std::vector<FactorRows> MarginalizationPrior::rowFactors(int min_rows) const {
  std::vector<FactorRows> out;
  for (size_t i = 0; i < blocks_.size();) {
    // Consecutive blocks' rows, at least min_rows of them (fewer, larger factors cost less
    // per-cell overhead in Ceres' Schur complement; more, smaller ones fewer flops).
    const int r0 = offsets_[i];
    int nr = 0;
    while (i < blocks_.size() && nr < min_rows) nr += blocks_[i++].tangentSize();
    std::vector<int> touched;
    for (size_t j = 0; j < blocks_.size(); ++j)
      if (J_.block(r0, offsets_[j], nr, blocks_[j].tangentSize()).cwiseAbs().maxCoeff() > 0)
        touched.push_back(static_cast<int>(j));
    if (touched.empty()) continue;  // all-zero rows (a dropped eigen-direction) carry nothing
    FactorRows f;
    for (int j : touched) f.blocks.push_back(blocks_[j].ptr);
    f.cost = new MarginalizationPriorRows(this, r0, nr, std::move(touched));
    out.push_back(std::move(f));
  }
  return out;
}

MarginalizationPriorRows::MarginalizationPriorRows(const MarginalizationPrior* prior, int row0,
                                                   int rows, std::vector<int> block_indices)
    : prior_(prior), row0_(row0), rows_(rows), blocks_(std::move(block_indices)) {
  for (int j : blocks_) mutable_parameter_block_sizes()->push_back(prior_->blocks_[j].ambient_size);
  set_num_residuals(rows_);
}

bool MarginalizationPriorRows::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  Eigen::Map<Eigen::VectorXd> r(residuals, rows_);
  r = prior_->r0_.segment(row0_, rows_);
  for (size_t a = 0; a < blocks_.size(); ++a) {
    const BlockSpec& spec = prior_->blocks_[blocks_[a]];
    const int nt = spec.tangentSize(), off = prior_->offsets_[blocks_[a]];
    Eigen::VectorXd dx(nt);
    Eigen::MatrixXd Jt;
    blockMinus(spec, parameters[a], prior_->x0_[blocks_[a]].data(), dx.data(),
               jacobians && jacobians[a] ? &Jt : nullptr);
    const auto Jrows = prior_->J_.block(row0_, off, rows_, nt);
    r += Jrows * dx;
    if (jacobians && jacobians[a]) {
      Eigen::Map<RowMatX> Ja(jacobians[a], rows_, spec.ambient_size);
      Ja = (Jrows * Jt) * blockMinusJacobian(spec, parameters[a]);
    }
  }
  return true;
}

void Marginalizer::declareBlock(const BlockSpec& spec) { specs_[spec.ptr] = spec; }

void Marginalizer::addResidual(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                               const std::vector<double*>& blocks) {
  for (double* b : blocks)
    if (!specs_.count(b)) throw std::logic_error("Marginalizer: undeclared parameter block");
  residuals_.push_back({cost, loss, blocks});
}

std::unique_ptr<MarginalizationPrior> Marginalizer::marginalize(const std::set<double*>& remove,
                                                                double eps) const {
  return marginalize(remove, {}, eps);
}

namespace {
/// A parameter block of the residuals being marginalized, looked up once per marginalize().
struct BlockInfo {
  const BlockSpec* spec = nullptr;
  int offset = -1;          ///< column in the dense system; -1 for a point block
  bool point = false;       ///< eliminated one by one (point_blocks)
  Eigen::MatrixXd plus_J;   ///< blockPlusJacobian at the block's value (empty until needed)
};

/// Reused buffers of linearizeResidual (no allocation per residual once grown).
struct LinearizeScratch {
  std::vector<RowMatX> Ja;
  std::vector<double*> jac_ptrs;
  std::vector<const double*> params;
};

/// Tangent Jacobians (residual and loss applied as Ceres does to first order) of a residual;
/// blocks[i] is described by info[idx[i]].
bool linearizeResidual(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                       const std::vector<double*>& blocks, const std::vector<int>& idx,
                       std::vector<BlockInfo>& info, LinearizeScratch* s, Eigen::VectorXd* r,
                       std::vector<Eigen::MatrixXd>* Jt) {
  const int m = cost->num_residuals();
  r->resize(m);
  if (s->Ja.size() < blocks.size()) s->Ja.resize(blocks.size());
  s->jac_ptrs.resize(blocks.size());
  for (size_t i = 0; i < blocks.size(); ++i) {
    s->Ja[i].resize(m, info[size_t(idx[i])].spec->ambient_size);
    s->jac_ptrs[i] = s->Ja[i].data();
  }
  s->params.assign(blocks.begin(), blocks.end());
  if (!cost->Evaluate(s->params.data(), r->data(), s->jac_ptrs.data())) return false;
  Jt->resize(blocks.size());
  for (size_t i = 0; i < blocks.size(); ++i) {
    BlockInfo& b = info[size_t(idx[i])];
    // The same product as with a fresh Jacobian each time: it only depends on the block's value.
    if (b.plus_J.size() == 0) b.plus_J = blockPlusJacobian(*b.spec, blocks[i]);
    (*Jt)[i] = s->Ja[i] * b.plus_J;
  }
  if (loss) {
    double rho[3];
    loss->Evaluate(r->squaredNorm(), rho);
    const double s2 = std::sqrt(std::max(rho[1], 0.0));
    *r *= s2;
    for (auto& J : *Jt) J *= s2;
  }
  return true;
}
}  // namespace

std::unique_ptr<MarginalizationPrior> Marginalizer::marginalize(
    const std::set<double*>& remove, const std::set<double*>& point_blocks, double eps) const {
  for (double* p : point_blocks)
    if (!remove.count(p)) throw std::logic_error("Marginalizer: a point block is not removed");
  // Blocks are ordered by first appearance in the added residuals (never by address), so the
  // result is bit-identical from run to run. Point blocks get no place in the dense system.
  std::vector<double*> order;
  std::set<double*> seen;
  for (const Residual& r : residuals_)
    for (double* b : r.blocks)
      if (remove.count(b) && !point_blocks.count(b) && seen.insert(b).second) order.push_back(b);
  const size_t n_removed_blocks = order.size();
  for (const Residual& r : residuals_)
    for (double* b : r.blocks)
      if (!remove.count(b) && seen.insert(b).second) order.push_back(b);
  if (order.size() == n_removed_blocks) return nullptr;

  std::map<double*, int> offset;
  int dim = 0, dim_m = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    offset[order[i]] = dim;
    dim += specs_.at(order[i]).tangentSize();
    if (i + 1 == n_removed_blocks) dim_m = dim;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);

  // Every block's spec, offset and kind once, and each residual's blocks as indices into them
  // (no map lookup in the loops below).
  std::vector<BlockInfo> info;
  std::unordered_map<const double*, int> index;
  std::vector<std::vector<int>> res_idx(residuals_.size());
  for (size_t k = 0; k < residuals_.size(); ++k)
    for (double* b : residuals_[k].blocks) {
      auto [it, fresh] = index.try_emplace(b, int(info.size()));
      if (fresh) {
        BlockInfo bi;
        bi.spec = &specs_.at(b);
        bi.point = point_blocks.count(b) > 0;
        const auto o = offset.find(b);
        if (o != offset.end()) bi.offset = o->second;
        info.push_back(std::move(bi));
      }
      res_idx[k].push_back(it->second);
    }
  LinearizeScratch scratch;
  Eigen::VectorXd r;               // one residual's value and tangent Jacobians (reused)
  std::vector<Eigen::MatrixXd> Jt;

  // Residuals of each point block, in order of appearance.
  std::vector<double*> points;
  std::vector<char> has_point(residuals_.size(), 0);
  std::map<double*, std::vector<size_t>> by_point;
  for (size_t k = 0; k < residuals_.size(); ++k) {
    const Residual& res = residuals_[k];
    double* pt = nullptr;
    for (size_t i = 0; i < res.blocks.size(); ++i)
      if (info[size_t(res_idx[k][i])].point) {
        if (pt) throw std::logic_error("Marginalizer: a residual touches two point blocks");
        pt = res.blocks[i];
      }
    if (!pt) continue;
    has_point[k] = 1;
    if (!by_point.count(pt)) points.push_back(pt);
    by_point[pt].push_back(k);
  }

  for (size_t k = 0; k < residuals_.size(); ++k) {
    const Residual& res = residuals_[k];
    if (has_point[k]) continue;  // handled with its point below (a prior has no point block)
    if (const auto* prior = dynamic_cast<const MarginalizationPrior*>(res.cost)) {
      // Linear prior: its Gauss-Newton block in O(n^2) (see linearize()).
      Eigen::MatrixXd Hp;
      Eigen::VectorXd gp;
      prior->linearize(&Hp, &gp);
      const auto& pb = prior->blocks();
      std::vector<int> po(pb.size());
      for (size_t i = 0, o = 0; i < pb.size(); o += pb[i].tangentSize(), ++i) po[i] = int(o);
      for (size_t i = 0; i < pb.size(); ++i) {
        const int oi = offset.at(pb[i].ptr), ni = pb[i].tangentSize();
        g.segment(oi, ni) += gp.segment(po[i], ni);
        for (size_t j = 0; j < pb.size(); ++j) {
          const int oj = offset.at(pb[j].ptr), nj = pb[j].tangentSize();
          H.block(oi, oj, ni, nj) += Hp.block(po[i], po[j], ni, nj);
        }
      }
      continue;
    }
    const std::vector<int>& idx = res_idx[k];
    if (!linearizeResidual(res.cost, res.loss, res.blocks, idx, info, &scratch, &r, &Jt))
      throw std::runtime_error("Marginalizer: a residual failed to evaluate");
    for (size_t i = 0; i < res.blocks.size(); ++i) {
      const int oi = info[size_t(idx[i])].offset;
      g.segment(oi, Jt[i].cols()) += Jt[i].transpose() * r;
      for (size_t j = 0; j < res.blocks.size(); ++j) {
        const int oj = info[size_t(idx[j])].offset;
        H.block(oi, oj, Jt[i].cols(), Jt[j].cols()) += Jt[i].transpose() * Jt[j];
      }
    }
  }

  // Point blocks: accumulate each point's 3x3 (or n x n) block, its coupling to the touched
  // dense columns, then subtract its Schur complement from the dense system.
  for (double* pt : points) {
    const int np = specs_.at(pt).tangentSize();
    struct Span {
      int local, global, size;  // columns [local, local + size) of Hpd = [global, ...) of H
    };
    std::vector<Span> spans;  // the dense blocks this point couples to, in order of appearance
    std::unordered_map<int, int> local;  // block index -> column of Hpd
    int d = 0;
    const std::vector<size_t>& of_point = by_point[pt];
    for (const size_t k : of_point)
      for (size_t i = 0; i < residuals_[k].blocks.size(); ++i) {
        const int bi = res_idx[k][i];
        if (residuals_[k].blocks[i] == pt || local.count(bi)) continue;
        local[bi] = d;
        const int n = info[size_t(bi)].spec->tangentSize();
        spans.push_back({d, info[size_t(bi)].offset, n});
        d += n;
      }
    Eigen::MatrixXd Hpp = Eigen::MatrixXd::Zero(np, np), Hpd = Eigen::MatrixXd::Zero(np, d);
    Eigen::VectorXd gpp = Eigen::VectorXd::Zero(np);
    for (const size_t k : of_point) {
      const Residual* res = &residuals_[k];
      const std::vector<int>& idx = res_idx[k];
      if (!linearizeResidual(res->cost, res->loss, res->blocks, idx, info, &scratch, &r, &Jt))
        throw std::runtime_error("Marginalizer: a residual failed to evaluate");
      int ip = -1;
      for (size_t i = 0; i < res->blocks.size(); ++i)
        if (res->blocks[i] == pt) ip = static_cast<int>(i);
      Hpp += Jt[ip].transpose() * Jt[ip];
      gpp += Jt[ip].transpose() * r;
      for (size_t i = 0; i < res->blocks.size(); ++i) {
        if (static_cast<int>(i) == ip) continue;
        const int li = local.at(idx[i]), oi = info[size_t(idx[i])].offset;
        Hpd.middleCols(li, Jt[i].cols()) += Jt[ip].transpose() * Jt[i];
        g.segment(oi, Jt[i].cols()) += Jt[i].transpose() * r;
        for (size_t j = 0; j < res->blocks.size(); ++j) {
          if (static_cast<int>(j) == ip) continue;
          const int oj = info[size_t(idx[j])].offset;
          H.block(oi, oj, Jt[i].cols(), Jt[j].cols()) += Jt[i].transpose() * Jt[j];
        }
      }
    }
    // Hpp^-1 by eigen-decomposition (tiny, may be singular for an unconstrained point).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Hpp + Hpp.transpose()));
    const double lmax = std::max(es.eigenvalues().maxCoeff(), 1e-300);
    Eigen::VectorXd isq(np);
    for (int i = 0; i < np; ++i)
      isq[i] = es.eigenvalues()[i] > eps * lmax ? 1.0 / std::sqrt(es.eigenvalues()[i]) : 0.0;
    const Eigen::MatrixXd S = isq.asDiagonal() * es.eigenvectors().transpose();  // S^T S = Hpp^+
    const Eigen::MatrixXd B = S * Hpd;
    const Eigen::VectorXd c = S * gpp;
    const Eigen::MatrixXd BtB = B.transpose() * B;
    const Eigen::VectorXd Btc = B.transpose() * c;
    // Block by block (the same element-wise subtractions as a scalar loop, cache-friendly).
    for (const Span& a : spans) {
      g.segment(a.global, a.size) -= Btc.segment(a.local, a.size);
      for (const Span& b2 : spans)
        H.block(a.global, b2.global, a.size, b2.size) -=
            BtB.block(a.local, b2.local, a.size, b2.size);
    }
  }

  const int dim_k = dim - dim_m;
  Eigen::MatrixXd Hs = H.bottomRightCorner(dim_k, dim_k);
  Eigen::VectorXd gs = g.tail(dim_k);
  if (dim_m > 0) {
    // H_mm is block diagonal in practice (one knot, independent landmarks): a Cholesky
    // factorisation, with an eigen-decomposition fallback for the semi-definite case.
    const Eigen::MatrixXd Hmm = 0.5 * (H.topLeftCorner(dim_m, dim_m) +
                                       H.topLeftCorner(dim_m, dim_m).transpose());
    const Eigen::MatrixXd Hkm = H.block(dim_m, 0, dim_k, dim_m);
    Eigen::MatrixXd X;  // Hmm^-1 Hmk
    Eigen::VectorXd y;  // Hmm^-1 g_m
    const detail::DenseCholesky chol(Hmm, dense_);
    if (chol.ok()) {
      X = Hkm.transpose();
      chol.solveInPlace(&X);
      y = chol.solve(g.head(dim_m));
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hmm);
      const double lmax = std::max(es.eigenvalues().maxCoeff(), 1e-300);
      Eigen::VectorXd inv = es.eigenvalues();
      for (int i = 0; i < inv.size(); ++i) inv[i] = inv[i] > eps * lmax ? 1.0 / inv[i] : 0.0;
      const Eigen::MatrixXd Hinv =
          es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
      X = Hinv * Hkm.transpose();
      y = Hinv * g.head(dim_m);
    }
    Hs -= Hkm * X;
    gs -= Hkm * y;
  }
  Hs = 0.5 * (Hs + Hs.transpose());
  // Square-root factor J with J^T J = Hs and r0 with J^T r0 = gs. Hs is positive definite in
  // exact arithmetic once the gauge prior is in, but its condition number (vision information
  // vs the 1e-5 gauge prior) can defeat a plain LLT; a relative jitter of 1e-9 on the diagonal
  // (far below any physical information) makes it factorise. The eigen-decomposition (about
  // 10x the cost) remains the fallback for a truly singular Hs.
  Eigen::MatrixXd J;
  Eigen::VectorXd r0;
  Eigen::MatrixXd Hj = Hs;
  const double dmax = std::max(Hs.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  for (int i = 0; i < Hj.rows(); ++i) Hj(i, i) += 1e-9 * std::abs(Hs(i, i)) + 1e-15 * dmax;
  const detail::DenseCholesky chol(Hj, dense_);
  const bool have_h = chol.ok();
  if (have_h) {
    J = chol.matrixU();
    r0 = chol.solveL(gs);
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
    const double lmax = std::max(es.eigenvalues().maxCoeff(), 1e-300);
    const Eigen::VectorXd s = es.eigenvalues();
    Eigen::VectorXd s_sqrt(s.size()), s_isqrt(s.size());
    for (int i = 0; i < s.size(); ++i) {
      const bool keep = s[i] > eps * lmax;
      s_sqrt[i] = keep ? std::sqrt(s[i]) : 0.0;
      s_isqrt[i] = keep ? 1.0 / std::sqrt(s[i]) : 0.0;
    }
    J = s_sqrt.asDiagonal() * es.eigenvectors().transpose();
    r0 = s_isqrt.asDiagonal() * es.eigenvectors().transpose() * gs;
  }

  std::vector<BlockSpec> kept;
  std::vector<std::vector<double>> x0;
  for (size_t i = n_removed_blocks; i < order.size(); ++i) {
    const BlockSpec& sp = specs_.at(order[i]);
    kept.push_back(sp);
    x0.emplace_back(sp.ptr, sp.ptr + sp.ambient_size);
  }
  if (have_h)  // J^T J = Hj, J^T r0 = gs exactly (up to rounding)
    return std::make_unique<MarginalizationPrior>(std::move(kept), std::move(x0), std::move(J),
                                                  std::move(r0), std::move(Hj), std::move(gs));
  return std::make_unique<MarginalizationPrior>(std::move(kept), std::move(x0), J, r0);
}

}  // namespace gpeio::backend
