// Writes small HDF5 files of MVSEC's layout (mvsec.h) with the HDF5 C API, for the MVSEC
// reader's tests and its fuzz target's seed.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gpeio::test {

/// One dataset to write: its path in the file, its dimensions and its values.
struct H5Array {
  std::string name;
  std::vector<hsize_t> dims;
  std::vector<double> values;         ///< written as float64 unless bytes is used
  std::vector<std::uint8_t> bytes;    ///< written as uint8 when not empty
};

/// Writes the arrays into a new HDF5 file at path (their groups created). The file is
/// small and byte-identical for the same arrays: latest format, compact storage (data in the
/// object header), no modification times.
inline void writeH5(const std::string& path, const std::vector<H5Array>& arrays) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);  // the root group's creation properties
  H5Pset_obj_track_times(fcpl, 0);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  H5Pclose(fcpl);
  H5Pclose(fapl);
  if (f < 0) throw std::runtime_error(path + ": H5Fcreate failed");
  // Groups made here (not as intermediate ones) so that they too carry no times.
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, 0);
  for (const H5Array& a : arrays)
    for (std::size_t pos = a.name.find('/'); pos != std::string::npos; pos = a.name.find('/', pos + 1)) {
      const std::string group = a.name.substr(0, pos);
      if (H5Lexists(f, group.c_str(), H5P_DEFAULT) <= 0) H5Gclose(H5Gcreate2(f, group.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT));
    }
  H5Pclose(gcpl);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_layout(dcpl, H5D_COMPACT);
  H5Pset_obj_track_times(dcpl, 0);
  for (const H5Array& a : arrays) {
    const hid_t space = H5Screate_simple(static_cast<int>(a.dims.size()), a.dims.data(), nullptr);
    const bool u8 = !a.bytes.empty();
    const hid_t ds = H5Dcreate2(f, a.name.c_str(), u8 ? H5T_NATIVE_UINT8 : H5T_IEEE_F64LE, space, lcpl,
                                dcpl, H5P_DEFAULT);
    if (ds < 0) throw std::runtime_error(path + ": H5Dcreate2 " + a.name + " failed");
    const herr_t st = u8 ? H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.bytes.data())
                         : H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data());
    if (st < 0) throw std::runtime_error(path + ": H5Dwrite " + a.name + " failed");
    H5Dclose(ds);
    H5Sclose(space);
  }
  H5Pclose(dcpl);
  H5Pclose(lcpl);
  H5Fclose(f);
}

/// The datasets of a small MVSEC data file: 10 events, 5 IMU samples, 2 frames of 4x3 pixels,
/// starting at t0_s (MVSEC stamps are absolute seconds).
inline std::vector<H5Array> mvsecData(double t0_s = 1504645177.0) {
  std::vector<H5Array> a;
  H5Array ev{"davis/left/events", {10, 4}, {}, {}};
  for (int i = 0; i < 10; ++i) {
    const double row[4] = {double(i % 4), double(i % 3), t0_s + 1e-3 * i, i % 2 ? 1.0 : -1.0};
    ev.values.insert(ev.values.end(), row, row + 4);
  }
  a.push_back(ev);
  H5Array imu{"davis/left/imu", {5, 6}, {}, {}}, imu_ts{"davis/left/imu_ts", {5}, {}, {}};
  for (int i = 0; i < 5; ++i) {
    const double row[6] = {0.1 * i, 0.2, 9.81, 0.01 * i, -0.02, 0.03};
    imu.values.insert(imu.values.end(), row, row + 6);
    imu_ts.values.push_back(t0_s + 2e-3 * i);
  }
  a.push_back(imu);
  a.push_back(imu_ts);
  H5Array img{"davis/left/image_raw", {2, 3, 4}, {}, {}};
  for (int i = 0; i < 24; ++i) img.bytes.push_back(static_cast<std::uint8_t>(10 * i));
  a.push_back(img);
  a.push_back({"davis/left/image_raw_ts", {2}, {t0_s + 1e-3, t0_s + 6e-3}, {}});
  return a;
}

/// A ground-truth file's datasets: 3 poses T_w_c, rotations about z by 0, 90, 180 degrees.
inline std::vector<H5Array> mvsecGroundTruth(double t0_s = 1504645177.0) {
  H5Array pose{"davis/left/pose", {3, 4, 4}, {}, {}}, ts{"davis/left/pose_ts", {3}, {}, {}};
  const double R[3][4] = {{1, 0, 0, 1}, {0, -1, 1, 0}, {-1, 0, 0, -1}};  // cos, -sin, sin, cos
  for (int i = 0; i < 3; ++i) {
    const double m[16] = {R[i][0], R[i][1], 0, double(i), R[i][2], R[i][3], 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
    pose.values.insert(pose.values.end(), m, m + 16);
    ts.values.push_back(t0_s + 0.01 * i);
  }
  return {pose, ts};
}

}  // namespace gpeio::test
