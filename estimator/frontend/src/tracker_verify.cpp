// Frame verification of the event tracker's features (FrameVerifyConfig in event_tracker.h).
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "tracker_worker.h"

namespace gpeio::frontend::detail {

namespace {
inline Eigen::Matrix2d rot(double t) {
  Eigen::Matrix2d R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  return R;
}
// theta of the rotation closest to R(theta)^T ~ A (polar decomposition of a 2x2 matrix).
inline double eventTheta(const Eigen::Matrix2d& A) {
  return std::atan2(A(0, 1) - A(1, 0), A(0, 0) + A(1, 1));
}
}  // namespace

void TrackerWorker::verifyOnFrame(const std::shared_ptr<const GradientImage>& frame,
                                  Timestamp t_ns, TrackerStats* stats,
                                  std::vector<FrameCheck>* checks) {
  const FrameVerifyConfig& vc = cfg_.verify;
  // Features tracked on a clipped patch (border_margin_px) are checked on its part inside.
  FrameAlignOptions ao = vc.align;
  const bool clipped_ok = cfg_.solver == PatchSolver::Linearized && cfg_.border_margin_px < half_;
  if (clipped_ok) ao.min_inside_fraction = std::min(ao.min_inside_fraction, cfg_.min_patch_fraction);
  for (size_t slot = 0; slot < slots_.size(); ++slot) {
    if (!slots_[slot] || !slots_[slot]->alive) continue;
    TrackedFeature& f = *slots_[slot];
    if (f.n_obs == 0 || !f.birth_tmpl || f.birth_tmpl.get() == frame.get()) continue;
    if (!f.falign.valid) {
      if (f.falign.half == half_) continue;  // built before and invalid: cannot be verified
      buildFrameAlignTemplate(*f.birth_tmpl, f.birth_px, half_, &f.falign);
      if (!f.falign.valid) continue;  // flat or border patch
    }
    const double dt = double(t_ns - f.last_obs_t_ns) * 1e-9;
    const Eigen::Vector2d c_pred = f.c + f.vel * std::max(0.0, dt);
    // Event warp: image offset u -> template offset R(theta) u; the image has rotated by
    // theta - theta_last since A_last was measured.
    const Eigen::Matrix2d A0 = rot(f.theta - f.theta_last).transpose() * f.A_last;
    const FrameAlignResult r = alignToFrame(f.falign, *frame, c_pred, A0, ao);
    ++stats->frame_checks;
    FrameCheck& rec = checks->emplace_back();
    rec.feature_id = f.id;
    rec.t_ns = t_ns;
    rec.last_obs_t_ns = f.last_obs_t_ns;
    rec.birth_t_ns = f.birth_t_ns;
    rec.birth_px = f.birth_px;
    rec.c_last = f.c;
    rec.vel = f.vel;
    rec.c_pred = c_pred;
    rec.c_aligned = r.valid ? r.c : c_pred;
    rec.ncc = r.ncc;
    rec.iterations = r.iterations;
    if (!r.valid && r.out_of_image) {  // near the border: the event side decides
      rec.outcome = FrameCheckOutcome::OutOfImage;
      continue;
    }
    const double off = r.valid ? (r.c - c_pred).norm() : 1e9;
    const double deform = r.valid ? affineDeformation(r.A) : 1e9;
    // A track's own speed only counts once a frame has confirmed it: a track that follows a
    // wrong direction from birth is fast too.
    const double max_qshift = quadrantShiftLimit(vc, f.frames_passed > 0 ? f.vel.norm() : 0.0);
    rec.deformation = r.valid ? deform : 0;
    rec.quadrant_shift = r.valid ? r.max_quadrant_shift : 0;
    rec.quadrant_limit = max_qshift;
    if (!r.valid || r.ncc < vc.min_ncc || r.ncc_min_quadrant < vc.min_quadrant_ncc) {
      ++stats->frame_dropped_ncc;
      rec.outcome = FrameCheckOutcome::DroppedNcc;
      remove(int(slot), t_ns, LossReason::FrameMismatch);
      continue;
    }
    if (off > vc.max_disagreement_px || deform > vc.max_deformation ||
        r.max_quadrant_shift > max_qshift) {
      ++stats->frame_dropped_offset;
      rec.outcome = FrameCheckOutcome::DroppedOffset;
      remove(int(slot), t_ns, LossReason::FrameMismatch);
      continue;
    }
    ++f.frames_passed;
    f.check_ncc = float(r.ncc);
    f.check_quadrant_shift = float(r.max_quadrant_shift);
    f.check_deformation = float(deform);
    const bool clipped = patchLeavesImage(r.c, half_, width_, height_);
    if (clipped && !clipped_ok) continue;  // the event update will report LeftImage
    // Patch shape relative to the event template: event-template offset -> image offset.
    const Eigen::Matrix2d A_evt = r.A * f.A_anchor.inverse();
    if (vc.correct_position) {
      f.c = r.c;
      f.theta = eventTheta(A_evt);
    }
    // Never re-anchor on a clipped patch: the new template would lack the part outside.
    if (!clipped && affineDeformation(A_evt) > vc.reanchor_deformation) {
      // The new frame becomes the event template at the birth patch's aligned position; its
      // frame is the image frame (theta = 0), the flow angle is re-expressed in it (template
      // angle = image angle + theta).
      f.phi = wrapAngle(f.phi - f.theta);
      f.theta = 0;
      f.c = r.c;
      f.c_ref = r.c;
      f.tmpl = frame;
      f.anchor_t_ns = t_ns;
      f.A_anchor = r.A;
      f.lin.valid = false;
      ++stats->frame_reanchored;
    }
    f.A_last = r.A;
    f.theta_last = f.theta;
    regrid(int(slot));
  }
}

}  // namespace gpeio::frontend::detail
