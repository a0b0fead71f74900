#include "gpeio/frontend/image_io.h"

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gpeio::frontend {

ImageF readIntensityImage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": image file not found");
  cv::Mat m = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error(path + ": cannot decode image");
  const double scale = m.depth() == CV_16U ? 1.0 / 65535.0 : (m.depth() == CV_8U ? 1.0 / 255.0 : 1.0);
  cv::Mat f;
  m.convertTo(f, CV_32F, scale);
  ImageF img(f.cols, f.rows);
  for (int y = 0; y < f.rows; ++y) {
    const float* row = f.ptr<float>(y);
    for (int x = 0; x < f.cols; ++x) img.at(x, y) = row[x];
  }
  return img;
}

void writeTrackOverlayPng(const std::string& path, const ImageF& frame,
                          const std::vector<VizTrack>& tracks, int scale, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path))
    throw std::runtime_error(path + ": exists (not overwriting)");
  if (frame.empty()) throw std::runtime_error(path + ": empty frame");
  scale = std::max(1, scale);
  cv::Mat g(frame.height, frame.width, CV_8U);
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x)
      g.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(255.0 * frame.at(x, y));
  cv::Mat big, rgb;
  cv::resize(g, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::cvtColor(big, rgb, cv::COLOR_GRAY2BGR);
  // Pixel centres are integer coordinates: centre of pixel x in the scaled image = (x+0.5)s.
  auto P = [&](const Eigen::Vector2d& p) {
    return cv::Point(int(std::lround((p.x() + 0.5) * scale * 16)),
                     int(std::lround((p.y() + 0.5) * scale * 16)));
  };
  for (const auto& t : tracks) {
    if (t.tail.empty()) continue;
    const std::uint64_t h = std::uint64_t(t.id) * 0x9E3779B97F4A7C15ull;
    const cv::Scalar col(64 + (h >> 8) % 192, 64 + (h >> 24) % 192, 64 + (h >> 40) % 192);
    for (size_t i = 1; i < t.tail.size(); ++i)
      cv::line(rgb, P(t.tail[i - 1]), P(t.tail[i]), col, 1, cv::LINE_AA, 4);
    cv::circle(rgb, P(t.tail.back()), 2 * 16, col, 1, cv::LINE_AA, 4);
  }
  if (!cv::imwrite(path, rgb)) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace gpeio::frontend
