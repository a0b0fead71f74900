// Event Camera Dataset (Mueggler et al., IJRR 2017) folder I/O, plus the simulator's extras.
//
// Files (t in decimal seconds unless stated; one record per line; '#' comment lines, blank
// lines, CRLF and a UTF-8 BOM are accepted everywhere):
//   events.txt        t x y p           p in {0,1} -> Event::polarity -1/+1
//   imu.txt           t ax ay az gx gy gz
//   groundtruth.txt   t px py pz qx qy qz qw    (T_w_b, Hamilton quaternion, renormalised)
//   images.txt        t images/frame_00000000.png   (path relative to the folder)
//   calib.txt         fx fy cx cy [k1 k2 p1 p2 [k3]]  (4, 8 or 9 values, radial-tangential)
//   groundtruth_full.txt  t_ns(integer) px py pz qx qy qz qw vx vy vz wx wy wz bax bay baz bgx bgy bgz
//   landmarks.txt     id x y z   (world frame)
//
// Reading rules (every violation throws ParseError "<file>:<line>: <what>"):
//   * timestamps are parsed exactly to int64 ns (see text.h); nan/inf, junk and wrong column
//     counts are errors; events must be non-decreasing in time, IMU / ground-truth / image
//     stamps strictly increasing;
//   * a last line without '\n' is accepted if it parses; if it does not, the error says
//     "truncated last line". EventReader can instead skip it (skip_truncated_last_line),
//     counting it in stats() and warnings(); the other readers always report it.
//     calib.txt is one line of values, so a cut in its last number would still parse: its
//     line must end with '\n' (the writer's and the ECD files' form);
//   * events.txt without any event is an error unless EventReaderConfig::allow_empty;
// Writers refuse to replace an existing file unless overwrite = true.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/text.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

struct EventReaderConfig {
  std::size_t batch_size = 1 << 16;  ///< maximum events returned per next()
  std::size_t chunk_bytes = 1 << 20; ///< file read size (memory use ~ chunk + batch)
  int width = 0, height = 0;         ///< sensor size; 0 = unknown (only x,y < 65536 checked)
  bool skip_truncated_last_line = false;  ///< default: a broken unterminated last line throws
  /// false: input without a single event (0 bytes, only comments) throws ParseError naming
  /// the file, since no consumer can use it; true: it reads as zero events (inspection).
  bool allow_empty = false;
};

struct EventReaderStats {
  std::uint64_t events = 0;
  std::uint64_t lines = 0;           ///< all lines, including comments and blanks
  std::uint64_t comment_or_blank_lines = 0;
  std::uint64_t slow_path_lines = 0;  ///< lines not in the plain "s.fffffffff x y p" form
  std::uint64_t truncated_lines_skipped = 0;
  std::uint64_t bytes = 0;            ///< bytes consumed so far
};

/// Streaming reader of events.txt with fixed memory (one read chunk plus one batch).
class EventReader {
 public:
  explicit EventReader(const std::string& path, const EventReaderConfig& cfg = {});
  explicit EventReader(LineReader lines, const EventReaderConfig& cfg = {});

  /// Clears `batch` and fills it with up to cfg.batch_size events; false when none are left.
  /// On bad input, the valid events of the lines before the bad one are returned first and
  /// the following call throws the ParseError (so nothing valid is lost, nothing is skipped).
  bool next(std::vector<Event>& batch);

  const EventReaderStats& stats() const { return stats_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::string& name() const { return lines_.name(); }

 private:
  bool parseLineSlow(std::string_view line, Event* ev);
  LineReader lines_;
  EventReaderConfig cfg_;
  EventReaderStats stats_;
  std::vector<std::string> warnings_;
  Timestamp last_t_;
  std::exception_ptr pending_;
  bool done_ = false;
};

/// Whole events.txt in memory (small files only; use EventReader for recordings).
std::vector<Event> readEvents(const std::string& path, const EventReaderConfig& cfg = {});

/// Streaming events.txt writer ("%.9f x y p" with p = 0/1). Throws std::invalid_argument on
/// a polarity other than +-1 or a decreasing timestamp, std::runtime_error on I/O failure.
class EventWriter {
 public:
  explicit EventWriter(const std::string& path, bool overwrite = false);
  ~EventWriter();  ///< without close(): the file is not written (OutputFile)
  EventWriter(const EventWriter&) = delete;
  EventWriter& operator=(const EventWriter&) = delete;
  void write(const Event* events, std::size_t n);
  void write(const std::vector<Event>& events) { write(events.data(), events.size()); }
  void close();
  std::uint64_t count() const { return count_; }

 private:
  void flush();
  std::string path_;
  std::unique_ptr<OutputFile> f_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
  std::uint64_t count_ = 0;
  Timestamp last_t_;
};
void writeEvents(const std::string& path, const std::vector<Event>& events, bool overwrite = false);

/// What readEcdImu repaired when given somewhere to count it (estimator/core/README.md,
/// "imu.txt repairs").
struct ImuRepairs {
  std::uint64_t duplicates_dropped = 0;  ///< exact repeats of the previous line's stamp and values
  std::uint64_t pairs_reordered = 0;     ///< swapped neighbour pairs put back in time order
  long first_line = 0;                   ///< line of the first repair (0: none)
};

/// Time order is strict: a repeated or decreasing stamp throws naming the line. With `repairs`
/// an exact repeat of the previous sample is dropped and a sample older than the previous one
/// but newer than the one before it (a swapped neighbour pair) is put back in order, both
/// counted; any other disorder still throws.
std::vector<ImuSample> readEcdImu(const std::string& path, ImuRepairs* repairs = nullptr);
std::vector<ImuSample> readEcdImu(LineReader& lines, ImuRepairs* repairs = nullptr);
/// Refuses a non-finite sample naming its time, unless allow_non_finite (the simulator's nan_imu
/// fault, which records them on purpose).
void writeEcdImu(const std::string& path, const std::vector<ImuSample>& imu, bool overwrite = false,
                 bool allow_non_finite = false);

/// groundtruth.txt (same layout as a TUM trajectory).
std::vector<StampedPose> readEcdGroundTruth(const std::string& path);
std::vector<StampedPose> readEcdGroundTruth(LineReader& lines);
void writeEcdGroundTruth(const std::string& path, const std::vector<StampedPose>& poses,
                         bool overwrite = false);

struct ImageStamp {
  Timestamp t_ns = 0;
  std::string path;  ///< as written in images.txt (relative to the folder)
};
/// check_files: every referenced image must exist (relative to the folder of images.txt).
std::vector<ImageStamp> readEcdImages(const std::string& path, bool check_files = true);
std::vector<ImageStamp> readEcdImages(LineReader& lines, const std::string& folder, bool check_files);
void writeEcdImages(const std::string& path, const std::vector<ImageStamp>& images,
                    bool overwrite = false);

/// calib.txt -> pinhole (4 values) or radtan (8/9 values) model; width/height as given.
CameraModel readEcdCalib(const std::string& path, int width = 0, int height = 0);
CameraModel readEcdCalib(LineReader& lines, int width = 0, int height = 0);
/// Throws std::invalid_argument for an equidistant camera (calib.txt cannot hold it).
void writeEcdCalib(const std::string& path, const CameraModel& cam, bool overwrite = false);

/// One row of groundtruth_full.txt (simulator output).
struct GroundTruthState {
  NavState state;  ///< t_ns, T_w_b, v_w, b_a, b_g
  Vec3 omega_b = Vec3::Zero();  ///< body angular rate, rad/s
};
std::vector<GroundTruthState> readGroundTruthFull(const std::string& path);
std::vector<GroundTruthState> readGroundTruthFull(LineReader& lines);
void writeGroundTruthFull(const std::string& path, const std::vector<GroundTruthState>& rows,
                          bool overwrite = false);

struct Landmark {
  std::int64_t id = 0;
  Vec3 p_w = Vec3::Zero();
};
std::vector<Landmark> readLandmarks(const std::string& path);
std::vector<Landmark> readLandmarks(LineReader& lines);
void writeLandmarks(const std::string& path, const std::vector<Landmark>& landmarks,
                    bool overwrite = false);

/// The files of an ECD-style folder; absent files are empty strings.
struct EcdFolder {
  std::string root, events, imu, groundtruth, images, calib;
  std::string camera_yaml, imu_yaml, groundtruth_full, landmarks, tracks_ideal;
};
/// The ECD files present in `dir` (regular files of EcdFolder's names), none required; throws
/// std::runtime_error "<dir>: not a directory".
EcdFolder listEcdFolder(const std::string& dir);
/// listEcdFolder, and throws std::runtime_error "<dir>: not an ECD folder (no events.txt)" if
/// events.txt is absent.
EcdFolder findEcdFolder(const std::string& dir);
/// Camera of the folder: camera.yaml (Kalibr camchain, with resolution and T_b_c) if present,
/// else calib.txt with the given size (T_b_c identity). nullopt if neither exists.
std::optional<CameraImuCalib> loadEcdCamera(const EcdFolder& folder, int width = 0, int height = 0);

}  // namespace gpeio::io
