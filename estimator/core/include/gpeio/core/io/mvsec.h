// MVSEC HDF5 reader (through Debian's libhdf5, C API), namespace gpeio::io. See README.md (section 3).
//
// The layout of MVSEC's NAME_data.hdf5 and NAME_gt.hdf5, one camera group (davis/left):
//   events        N x 4 float64: x, y, t (seconds), polarity (-1 or +1)
//   imu, imu_ts   N x 6 float64 (accelerometer x y z in m/s^2, gyroscope x y z in rad/s), N
//   image_raw, image_raw_ts   N x H x W uint8 (gray), N
//   pose, pose_ts N x 4 x 4 float64 (T_w_c: the left camera in the world), N      (gt file)
// as MVSEC's converter writes them (daniilidis-group/mvsec tools/mvsec_simple_reader/
// mvsec_h5py.py: convert_events, convert_imu, convert_images, convert_odom(..., 'pose'); the
// IMU columns and the event polarity are mvsec_reader.py's IMUReader and EventReader).
// Every read is a hyperslab of at most a batch of rows, so memory stays one batch whatever
// the file size. Times are float64 seconds -> int64 ns rounded to the nearest ns.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/io/recording.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

struct MvsecReaderConfig {
  std::string group = "davis/left";      ///< camera group whose datasets are read
  std::size_t batch_rows = 1 << 14;      ///< rows per hyperslab read of IMU and poses
  std::size_t max_frame_bytes = 64u << 20;  ///< larger image_raw frames are rejected
};

class MvsecReader {
 public:
  /// Opens the file read-only; throws RecordError on a missing file or one HDF5 cannot open.
  explicit MvsecReader(const std::string& path, const MvsecReaderConfig& cfg = {});
  ~MvsecReader();
  MvsecReader(const MvsecReader&) = delete;
  MvsecReader& operator=(const MvsecReader&) = delete;

  const std::string& path() const { return path_; }
  /// Whether GROUP/name exists as a dataset (e.g. "events", "pose").
  bool has(const std::string& name) const;
  /// "FILE GROUP/name", for messages.
  std::string where(const std::string& name) const;
  /// Sensor size from image_raw's dimensions; 0 x 0 without frames.
  int width() const { return width_; }
  int height() const { return height_; }

  /// Clears `batch`, fills it with the next up to max events (one hyperslab); false at the
  /// end. Throws RecordError naming the row for a wrong shape, a pixel outside [0, 65535]
  /// (or the sensor), a polarity other than -1 / +1, a non-finite or decreasing time; the
  /// valid events of the hyperslab before a bad row are returned first, the error next call.
  bool nextEvents(std::vector<Event>& batch, std::size_t max);
  /// All IMU samples (imu + imu_ts), stamps strictly increasing, values finite.
  std::vector<ImuSample> readImu();
  /// image_raw_ts, strictly increasing (one per image_raw frame); read once, then kept.
  const std::vector<Timestamp>& frameStamps();
  /// Frame i of image_raw (mono8), stamped image_raw_ts[i].
  RecordedFrame readFrame(std::size_t i);
  /// pose + pose_ts as T_w_c poses (rotation orthonormal to 1e-4, re-orthonormalised; last
  /// row 0 0 0 1), stamps strictly increasing.
  std::vector<StampedPose> readPoses();

 private:
  struct Impl;
  std::string path_;
  MvsecReaderConfig cfg_;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
  std::vector<Timestamp> frame_t_;
  bool frame_t_read_ = false;
  std::uint64_t event_row_ = 0;
  std::shared_ptr<RecordError> pending_;  ///< error of the row after the last batch returned
  Timestamp last_event_t_ = INT64_MIN;
};

}  // namespace gpeio::io
