// See mvsec.h. Debian's serial libhdf5 is not thread-safe, so every HDF5 call of this file
// runs under one mutex (sources are read from several threads at once).
#include "gpeio/core/io/mvsec.h"

#include <hdf5.h>

#include <cmath>
#include <mutex>

#include <Eigen/Geometry>

namespace gpeio::io {

namespace {

std::mutex& hdf5Mutex() {
  static std::mutex m;
  return m;
}

/// Takes the HDF5 lock; the first time, turns off HDF5's own error printing (errors are ours).
std::unique_lock<std::mutex> lockHdf5() {
  std::unique_lock<std::mutex> lock(hdf5Mutex());
  static const bool quiet = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)quiet;
  return lock;
}

/// An HDF5 handle closed on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// A dataset's shape and element class.
struct Shape {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
};

// Rows reserved up front: a corrupt file may declare any row count (read rows then fail).
constexpr std::uint64_t kReserveRows = 1 << 16;

bool finiteTime(double t) { return std::isfinite(t) && std::abs(t) <= kMaxAbsSeconds; }

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

struct MvsecReader::Impl {
  hid_t file = -1;
  hid_t events = -1;  ///< the events dataset, open while streaming
  std::uint64_t event_rows = 0;
  ~Impl() {
    if (events >= 0) H5Dclose(events);
    if (file >= 0) H5Fclose(file);
  }
};

namespace {

/// Whether every component of `path` exists (H5Lexists fails on a missing intermediate group).
bool linkExists(hid_t file, const std::string& path) {
  for (std::size_t pos = path.find('/'); ; pos = path.find('/', pos + 1)) {
    const std::string prefix = path.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

Shape shapeOf(hid_t ds) {
  Shape s;
  Handle space(H5Dget_space(ds), H5Sclose);
  Handle type(H5Dget_type(ds), H5Tclose);
  if (!space.ok() || !type.ok()) return s;
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > 8) return s;
  s.dims.resize(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), s.dims.data(), nullptr);
  s.type_class = H5Tget_class(type.get());
  s.type_size = H5Tget_size(type.get());
  return s;
}

std::string dimsText(const std::vector<hsize_t>& d) {
  std::string s;
  for (hsize_t x : d) s += (s.empty() ? "" : " x ") + std::to_string(x);
  return s.empty() ? "a scalar" : s;
}

}  // namespace

MvsecReader::MvsecReader(const std::string& path, const MvsecReaderConfig& cfg)
    : path_(path), cfg_(cfg), impl_(std::make_unique<Impl>()) {
  if (cfg_.batch_rows == 0) throw std::invalid_argument("MvsecReaderConfig: batch_rows must be positive");
  const auto lock = lockHdf5();
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) std::fclose(f);
  else throw RecordError(path, "file", -1, "cannot open");
  impl_->file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (impl_->file < 0) throw RecordError(path, "file", -1, "HDF5 cannot open it (not HDF5, truncated or corrupt)");
  const std::string image = cfg_.group + "/image_raw";
  if (linkExists(impl_->file, image)) {
    Handle ds(H5Dopen2(impl_->file, image.c_str(), H5P_DEFAULT), H5Dclose);
    const Shape s = ds.ok() ? shapeOf(ds.get()) : Shape{};
    if (s.dims.size() != 3 || s.type_class != H5T_INTEGER || s.type_size != 1)
      throw RecordError(path, image, -1, "must be N x H x W uint8, is " + dimsText(s.dims) +
                                            (s.type_class == H5T_INTEGER ? "" : " (not integer)"));
    if (s.dims[1] == 0 || s.dims[2] == 0 || s.dims[1] > 65535 || s.dims[2] > 65535 ||
        s.dims[1] * s.dims[2] > cfg_.max_frame_bytes)
      throw RecordError(path, image, -1, "frame size " + std::to_string(s.dims[2]) + "x" +
                                            std::to_string(s.dims[1]) + " outside [1, 65535] or above " +
                                            std::to_string(cfg_.max_frame_bytes) + " bytes");
    height_ = static_cast<int>(s.dims[1]);
    width_ = static_cast<int>(s.dims[2]);
  }
}

MvsecReader::~MvsecReader() {
  const auto lock = lockHdf5();
  impl_.reset();
}

bool MvsecReader::has(const std::string& name) const {
  const auto lock = lockHdf5();
  const std::string p = cfg_.group + "/" + name;
  if (!linkExists(impl_->file, p)) return false;
  H5O_info_t info;
  return H5Oget_info_by_name(impl_->file, p.c_str(), &info, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_DATASET;
}

std::string MvsecReader::where(const std::string& name) const { return path_ + " " + cfg_.group + "/" + name; }

namespace {

/// Opens GROUP/name and checks its rank, inner dimensions (0 = any) and element class.
/// Returns the dataset (caller closes) and its row count.
hid_t openChecked(hid_t file, const std::string& path, const std::string& name,
                  const std::vector<hsize_t>& inner, H5T_class_t cls, const char* layout,
                  std::uint64_t* rows) {
  if (!linkExists(file, name)) throw RecordError(path, name, -1, "missing (expected " + std::string(layout) + ")");
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw RecordError(path, name, -1, "is not a dataset (expected " + std::string(layout) + ")");
  const Shape s = shapeOf(ds);
  bool ok = s.dims.size() == inner.size() + 1 && s.type_class == cls;
  for (std::size_t i = 0; ok && i < inner.size(); ++i) ok = inner[i] == 0 || s.dims[i + 1] == inner[i];
  if (!ok) {
    H5Dclose(ds);
    throw RecordError(path, name, -1, "has shape " + dimsText(s.dims) +
                                          (s.type_class == cls ? "" : cls == H5T_FLOAT ? " (not float)" : " (not integer)") +
                                          ", expected " + layout);
  }
  *rows = s.dims[0];
  return ds;
}

/// Reads rows [row0, row0 + n) of a dataset whose rows hold `per_row` values, as `mem_type`.
void readRows(hid_t ds, const std::string& path, const std::string& name, std::uint64_t row0, std::uint64_t n,
              std::size_t rank, hid_t mem_type, void* out) {
  Handle file_space(H5Dget_space(ds), H5Sclose);
  std::vector<hsize_t> dims(rank), start(rank, 0), count(rank);
  H5Sget_simple_extent_dims(file_space.get(), dims.data(), nullptr);
  count = dims;
  start[0] = row0;
  count[0] = n;
  Handle mem_space(H5Screate_simple(static_cast<int>(rank), count.data(), nullptr), H5Sclose);
  if (!file_space.ok() || !mem_space.ok() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
      H5Dread(ds, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, out) < 0)
    throw RecordError(path, name + " rows " + std::to_string(row0) + "-" + std::to_string(row0 + n - 1), -1,
                      "HDF5 read failed (truncated or corrupt file)");
}

/// Calls fn(row, values) for every row of a float dataset of `per_row` values a row, reading
/// `batch` rows per hyperslab.
template <class Fn>
void forEachRow(hid_t ds, const std::string& path, const std::string& name, std::uint64_t n, std::size_t per_row,
                std::size_t rank, std::size_t batch, Fn&& fn) {
  std::vector<double> b;
  for (std::uint64_t r0 = 0; r0 < n; r0 += batch) {
    const std::uint64_t k = std::min<std::uint64_t>(batch, n - r0);
    b.resize(static_cast<std::size_t>(k) * per_row);
    readRows(ds, path, name, r0, k, rank, H5T_NATIVE_DOUBLE, b.data());
    for (std::uint64_t i = 0; i < k; ++i) fn(r0 + i, &b[static_cast<std::size_t>(i) * per_row]);
  }
}

/// A 1-D float dataset of `rows` stamps in seconds -> ns, checked finite and strictly increasing.
std::vector<Timestamp> readStamps(hid_t file, const std::string& path, const std::string& name,
                                  std::uint64_t rows, std::size_t batch) {
  std::uint64_t n = 0;
  Handle ds(openChecked(file, path, name, {}, H5T_FLOAT, "N float64 seconds", &n), H5Dclose);
  if (n != rows)
    throw RecordError(path, name, -1, "has " + std::to_string(n) + " stamps for " + std::to_string(rows) + " rows");
  std::vector<Timestamp> out;
  out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(n, kReserveRows)));
  forEachRow(ds.get(), path, name, n, 1, 1, batch, [&](std::uint64_t r, const double* v) {
    const double t = *v;
    const std::string row = name + " row " + std::to_string(r);
    if (!finiteTime(t)) throw RecordError(path, row, -1, "time " + fmt(t) + " s is not a finite time");
    const Timestamp t_ns = fromSeconds(t);
    if (!out.empty() && t_ns <= out.back())
      throw RecordError(path, row, -1, "time " + fmt(t) + " s is not after the previous row's (" +
                                           fmt(out.back() * 1e-9) + " s)");
    out.push_back(t_ns);
  });
  return out;
}

}  // namespace

bool MvsecReader::nextEvents(std::vector<Event>& batch, std::size_t max) {
  batch.clear();
  if (max == 0) throw std::invalid_argument("nextEvents: max must be positive");
  if (pending_) throw *pending_;
  const auto lock = lockHdf5();
  const std::string name = cfg_.group + "/events";
  if (impl_->events < 0)
    impl_->events = openChecked(impl_->file, path_, name, {4}, H5T_FLOAT, "N x 4 float64 (x, y, t, p)",
                                &impl_->event_rows);
  if (event_row_ >= impl_->event_rows) return false;
  const std::uint64_t k = std::min<std::uint64_t>(max, impl_->event_rows - event_row_);
  std::vector<double> b(static_cast<std::size_t>(4 * k));
  readRows(impl_->events, path_, name, event_row_, k, 2, H5T_NATIVE_DOUBLE, b.data());
  batch.reserve(static_cast<std::size_t>(k));
  const double w = width_ > 0 ? width_ : 65536, h = height_ > 0 ? height_ : 65536;
  std::string error;
  std::uint64_t i = 0;
  for (; i < k; ++i) {
    const double* r = &b[static_cast<std::size_t>(4 * i)];
    const Timestamp t_ns = finiteTime(r[2]) ? fromSeconds(r[2]) : 0;
    if (!(r[0] >= 0 && r[0] < w && r[1] >= 0 && r[1] < h) || r[0] != std::floor(r[0]) || r[1] != std::floor(r[1]))
      error = "pixel (" + fmt(r[0]) + ", " + fmt(r[1]) + ") is not an integer pixel of the " +
              (width_ > 0 ? std::to_string(width_) + "x" + std::to_string(height_) + " sensor" : "65536x65536 range");
    else if (!finiteTime(r[2]))
      error = "time " + fmt(r[2]) + " s is not a finite time";
    else if (r[3] != 1 && r[3] != -1)
      error = "polarity " + fmt(r[3]) + " is not -1 or +1";
    else if (t_ns < last_event_t_)
      error = "time " + fmt(r[2]) + " s is before the previous event's (" + fmt(last_event_t_ * 1e-9) + " s)";
    if (!error.empty()) break;
    Event e;
    e.t_ns = t_ns;
    e.x = static_cast<std::uint16_t>(r[0]);
    e.y = static_cast<std::uint16_t>(r[1]);
    e.polarity = r[3] > 0 ? 1 : -1;
    last_event_t_ = t_ns;
    batch.push_back(e);
  }
  event_row_ += i;
  if (!error.empty()) {
    // The valid events before the bad row are delivered first; the error comes next call.
    auto e = std::make_shared<RecordError>(path_, name + " row " + std::to_string(event_row_), -1, error);
    if (batch.empty()) throw *e;
    pending_ = std::move(e);
  }
  return true;
}

std::vector<ImuSample> MvsecReader::readImu() {
  const auto lock = lockHdf5();
  const std::string name = cfg_.group + "/imu";
  std::uint64_t n = 0;
  Handle ds(openChecked(impl_->file, path_, name, {6}, H5T_FLOAT, "N x 6 float64 (accelerometer, gyroscope)", &n),
            H5Dclose);
  const std::vector<Timestamp> t = readStamps(impl_->file, path_, name + "_ts", n, cfg_.batch_rows);
  std::vector<ImuSample> out;
  out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(n, kReserveRows)));
  forEachRow(ds.get(), path_, name, n, 6, 2, cfg_.batch_rows, [&](std::uint64_t row, const double* r) {
    for (int j = 0; j < 6; ++j)
      if (!std::isfinite(r[j]))
        throw RecordError(path_, name + " row " + std::to_string(row), -1,
                          "column " + std::to_string(j) + " is " + fmt(r[j]) + " (must be finite)");
    ImuSample& s = out.emplace_back();
    s.t_ns = t[static_cast<std::size_t>(row)];
    s.accel = Vec3(r[0], r[1], r[2]);
    s.gyro = Vec3(r[3], r[4], r[5]);
  });
  return out;
}

const std::vector<Timestamp>& MvsecReader::frameStamps() {
  if (frame_t_read_) return frame_t_;
  const auto lock = lockHdf5();
  const std::string name = cfg_.group + "/image_raw";
  std::uint64_t n = 0;
  Handle ds(openChecked(impl_->file, path_, name, {0, 0}, H5T_INTEGER, "N x H x W uint8", &n), H5Dclose);
  frame_t_ = readStamps(impl_->file, path_, name + "_ts", n, cfg_.batch_rows);
  frame_t_read_ = true;
  return frame_t_;
}

RecordedFrame MvsecReader::readFrame(std::size_t i) {
  const std::vector<Timestamp>& t = frameStamps();
  const auto lock = lockHdf5();
  const std::string name = cfg_.group + "/image_raw";
  if (i >= t.size())
    throw RecordError(path_, name, -1, "frame " + std::to_string(i) + " asked, the file has " + std::to_string(t.size()));
  std::uint64_t n = 0;
  Handle ds(openChecked(impl_->file, path_, name, {0, 0}, H5T_INTEGER, "N x H x W uint8", &n), H5Dclose);
  RecordedFrame f;
  f.t_ns = t[i];
  f.width = width_;
  f.height = height_;
  f.channels = 1;
  f.encoding = "mono8";
  f.pixels.resize(std::size_t(width_) * std::size_t(height_));
  readRows(ds.get(), path_, name, i, 1, 3, H5T_NATIVE_UINT8, f.pixels.data());
  return f;
}

std::vector<StampedPose> MvsecReader::readPoses() {
  const auto lock = lockHdf5();
  const std::string name = cfg_.group + "/pose";
  std::uint64_t n = 0;
  Handle ds(openChecked(impl_->file, path_, name, {4, 4}, H5T_FLOAT, "N x 4 x 4 float64 (T_w_c)", &n), H5Dclose);
  const std::vector<Timestamp> t = readStamps(impl_->file, path_, name + "_ts", n, cfg_.batch_rows);
  std::vector<StampedPose> out;
  out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(n, kReserveRows)));
  forEachRow(ds.get(), path_, name, n, 16, 3, cfg_.batch_rows, [&](std::uint64_t r, const double* v) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(v);
    const std::string row = name + " row " + std::to_string(r);
    if (!M.allFinite()) throw RecordError(path_, row, -1, "matrix is not finite");
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
      throw RecordError(path_, row, -1, "last row must be 0 0 0 1");
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0)
      throw RecordError(path_, row, -1, "rotation is not orthonormal (to 1e-4)");
    Eigen::Quaterniond q(R);
    q.normalize();
    out.push_back({t[static_cast<std::size_t>(r)], SE3d(q, M.topRightCorner<3, 1>())});
  });
  return out;
}

}  // namespace gpeio::io
