// The event tracker's pixel-error model, as measured against the simulator's truth on the four
// consistency scenes (reports/frontend/track_error_process.md; estimator/backend/README.md,
// "Observation model"): `gpeio track` declares it in its track files and `gpeio run` from
// events hands it to the back-end.
#pragma once

#include "gpeio/core/io/tracks.h"

namespace gpeio::frontend {

/// Marginal error per axis and the correlation of two observations of one track dt apart,
/// corr_share exp(-dt / corr_time_s). The share and time are the autocorrelation's fit over
/// 5 ms - 0.5 s; sigma, 0.24 px, is below the error's RMS (0.27 px) because the back-end's
/// consistency and accuracy on the four scenes are best there (reports/backend/observation_model.md).
inline io::TrackErrorModel eventTrackerErrorModel() {
  io::TrackErrorModel m;
  m.sigma_px = 0.24;
  m.corr_share = 0.6;
  m.corr_time_s = 0.2;
  return m;
}

}  // namespace gpeio::frontend
