// A recording as a set of streams, whatever its container (namespace gpeio::io): events
// (pulled in time-ordered batches, never the whole file), IMU samples, frames (stamps first,
// pixels decoded one frame at a time on request), ground truth (poses, and full states when
// present), the simulator's landmarks, and the calibration (camera model, T_b_c, IMU noise,
// each with whether the recording gives it). openDataset(path) picks the reader from the
// container it detects (ECD folder, AEDAT4, ROS1 bag, MVSEC HDF5); the live pipeline
// (gpeio::pipeline, hence `gpeio run` and `gpeio bench-backend`), `gpeio track` and
// `gpeio inspect` read recordings through it, so a new container reader plugs in once (see
// estimator/core/README.md).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/image.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

/// The streams a recording may hold.
enum class DatasetStream { Events, Imu, Frames, GroundTruth, GroundTruthStates, Landmarks };
const char* datasetStreamName(DatasetStream s);

struct EventStreamOptions {
  std::size_t batch_size = 1 << 16;  ///< most events returned per next()
  int width = 0, height = 0;         ///< sensor size for the coordinate check; 0 = unknown
};

/// Events of a recording in time order, one batch at a time (memory: one batch plus the
/// reader's buffer).
class EventStream {
 public:
  virtual ~EventStream() = default;
  /// Clears `batch` and fills it with the next events (t_ns non-decreasing, also across
  /// calls); false when none are left. Bad data throws naming the source and the position,
  /// after the valid events before it were returned.
  virtual bool next(std::vector<Event>& batch) = 0;
};

/// One frame of the recording: its time and where its pixels are (no pixels yet).
struct FrameRef {
  Timestamp t_ns = 0;
  std::string location;  ///< image file, or the container's address of the frame
};

/// Decodes an image file to gray intensity in [0, 1]. Core has no image codec: a container
/// that stores frames as files needs one (the front-end's readIntensityImage).
using ImageDecoder = std::function<ImageF(const std::string& path)>;

struct DatasetCalibration {
  CameraImuCalib camera_imu;      ///< camera model and T_b_c (identity when not known)
  bool has_camera = false;        ///< the recording gives a camera model
  bool extrinsics_known = false;  ///< T_b_c comes from the recording (else identity)
  ImuNoise imu_noise;             ///< ImuNoise defaults when not known
  bool imu_noise_known = false;   ///< the recording gives the IMU noise densities
};

/// A recording. Methods are const and may be called from several threads at once (each
/// openEvents() call is an independent stream). Absent streams give empty results; bad data
/// throws naming the file (and line) and what is allowed.
class DatasetSource {
 public:
  virtual ~DatasetSource() = default;
  /// Container name, one of knownDatasetFormats().
  virtual std::string format() const = 0;
  /// The path the dataset was opened from.
  virtual const std::string& path() const = 0;
  virtual bool has(DatasetStream s) const = 0;
  /// Where the stream is (or would be) in the recording, for messages: a file, a topic.
  virtual std::string where(DatasetStream s) const = 0;

  /// Throws std::runtime_error naming where(Events) when the recording has no events.
  virtual std::unique_ptr<EventStream> openEvents(const EventStreamOptions& o) const = 0;
  virtual std::vector<ImuSample> imu() const = 0;
  /// Frame times (strictly increasing) and locations; pixels stay in the recording.
  virtual std::vector<FrameRef> frames() const = 0;
  /// The pixels of one frame of frames(), gray in [0, 1].
  virtual ImageF loadFrame(const FrameRef& f) const = 0;
  virtual std::vector<StampedPose> groundTruthPoses() const = 0;
  /// Full states (velocity, biases, body rate) when the recording has them (the simulator's).
  virtual std::vector<GroundTruthState> groundTruthStates() const = 0;
  /// World landmarks (the simulator's), keyed by the feature ids of its ideal tracks.
  virtual std::vector<Landmark> landmarks() const = 0;
  virtual DatasetCalibration calibration() const = 0;
};

/// Calibration files given on the command line, overriding what a dataset gives (the rule is
/// applyCalibrationFiles', kalibr.h).
struct CalibrationFiles {
  std::string camchain;  ///< --calib: Kalibr camchain(-imucam) yaml (cam0) or ECD calib.txt; "" = none
  std::string imu;       ///< --imu-calib: Kalibr IMU noise yaml; "" = none
};

/// What openDataset may need besides the path.
struct DatasetOpenOptions {
  ImageDecoder decode_image;  ///< for frames stored as image files; empty: loadFrame throws
  /// Which topic (bag) or stream (AEDAT4: id or output name) feeds a stream, keyed by one of
  /// datasetTopicKeys(); needed only when the recording has several candidates of the type.
  std::map<std::string, std::string> topics;
  /// Calibration files over the recording's own, by applyCalibrationFiles (kalibr.h): a file
  /// that gives no T_b_c keeps the recording's. Empty = the recording's calibration.
  CalibrationFiles calibration;
  /// When set, receives applyCalibrationFiles' lines saying where the camera, T_b_c and IMU
  /// noise come from (filled even without calibration files).
  std::string* calibration_sources = nullptr;
  /// MVSEC ground-truth file; empty = NAME_gt.hdf5 beside a NAME_data.hdf5, when present.
  std::string groundtruth_file;
};

/// The keys of DatasetOpenOptions::topics: events, imu, frames, camera_info, groundtruth.
const std::vector<std::string>& datasetTopicKeys();

/// Adds "KEY=TOPIC" (as given to `--topic`) to o.topics. Throws std::invalid_argument naming
/// the text and the allowed keys when it is not of that form or the key is unknown.
void addTopicChoice(DatasetOpenOptions& o, const std::string& key_eq_topic);

/// The containers openDataset recognises, each with what identifies it.
std::vector<std::string> knownDatasetFormats();

/// Opens the recording at `path` with the reader of the container it detects (detect.h).
/// Throws std::runtime_error naming the path when it does not exist or when no known
/// container fits, listing knownDatasetFormats().
std::unique_ptr<DatasetSource> openDataset(const std::string& path,
                                           const DatasetOpenOptions& o = {});

/// The ECD-layout text folder (ecd.h): events.txt, imu.txt, images.txt, groundtruth.txt,
/// camera.yaml or calib.txt, imu.yaml, groundtruth_full.txt, landmarks.txt.
std::unique_ptr<DatasetSource> openEcdDataset(const std::string& dir,
                                              const DatasetOpenOptions& o = {});

/// An AEDAT4 recording (aedat4.h): EVTS, IMUS and FRME streams; no calibration, no ground truth.
std::unique_ptr<DatasetSource> openAedat4Dataset(const std::string& path,
                                                 const DatasetOpenOptions& o = {});

/// A ROS1 bag (rosbag.h): events, IMU, images, CameraInfo (the camera) and PoseStamped or
/// Odometry (ground-truth poses) topics.
std::unique_ptr<DatasetSource> openRosbagDataset(const std::string& path,
                                                 const DatasetOpenOptions& o = {});

/// An MVSEC HDF5 file (mvsec.h): a NAME_data.hdf5 (davis/left events, imu, image_raw) with
/// its ground truth from o.groundtruth_file or NAME_gt.hdf5, or a ground-truth file alone.
std::unique_ptr<DatasetSource> openMvsecDataset(const std::string& path,
                                                const DatasetOpenOptions& o = {});

/// `base` with the calibration file `path` applied as `--calib` is (applyCalibrationFiles): a
/// Kalibr camchain (isKalibrYaml: camera, T_b_c when it has T_cam_imu, IMU noise when it holds
/// the noise keys) or else an ECD calib.txt (camera only); what the file does not give stays
/// `base`'s. Throws naming the file (and line or key).
DatasetCalibration calibrationFromFile(const std::string& path, const DatasetCalibration& base = {});

/// `source` with calibration() replaced by `calib` (every stream is the source's).
std::unique_ptr<DatasetSource> withCalibration(std::shared_ptr<const DatasetSource> source,
                                               const DatasetCalibration& calib);

}  // namespace gpeio::io
