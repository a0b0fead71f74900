// gpeio convert <recording> --out DIR: an AEDAT4 recording or a ROS1 bag written as an ECD
// text folder (events.txt, imu.txt, images.txt + images/frame_NNNNNNNN.png; no calib.txt,
// the recordings carry no calibration). Written to DIR.partial, renamed to DIR when complete.
// Exit code 0 on success, 1 when the recording is malformed or a write fails, 2 for bad usage.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "commands.h"
#include "gpeio/core/io/aedat4.h"
#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/rosbag.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;
using namespace gpeio::io;

/// Which stream (AEDAT4 id) or topic (bag) to take for each kind; empty = the only one.
struct ConvertSources {
  std::string events, imu, images;  ///< AEDAT4: stream id as digits; bag: topic name
};

Aedat4ReaderConfig aedat4Config(const std::string& source) {
  Aedat4ReaderConfig c;
  if (!source.empty()) {
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(source, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != source.size() || id < 0)
      throw std::invalid_argument("AEDAT4 stream '" + source + "' is not a stream id (a non-negative integer)");
    c.stream_id = id;
  }
  return c;
}

RosbagReaderConfig bagConfig(const std::string& source) {
  RosbagReaderConfig c;
  c.topic = source;
  return c;
}

void writeFrame(const std::string& path, const RecordedFrame& f) {
  const int type = f.channels == 1 ? CV_8UC1 : f.channels == 3 ? CV_8UC3 : CV_8UC4;
  cv::Mat m(f.height, f.width, type, const_cast<std::uint8_t*>(f.pixels.data()));
  cv::Mat bgr = m;
  if (f.encoding == "rgb8") cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);  // PNG encoding takes BGR
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error(path + ": PNG encoding failed");
  OutputFile out(path, OutputFile::Mode::Create);  // checked writes, like every output
  out.write(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  out.commit();
}

struct ConvertCounts {
  std::uint64_t events = 0, imu = 0, frames = 0;
};

template <class Reader, class Config>
ConvertCounts convertWith(const std::string& in, const fs::path& dir, const ConvertSources& src,
                          Config (*config)(const std::string&)) {
  ConvertCounts n;
  {
    Reader r(in, config(src.events));
    EventWriter w((dir / "events.txt").string());
    std::vector<Event> b;
    while (r.nextEvents(b, 1 << 16)) w.write(b);
    w.close();
    n.events = w.count();
  }
  {
    Reader r(in, config(src.imu));
    std::vector<ImuSample> b, all;
    while (r.nextImu(b, 1 << 12)) all.insert(all.end(), b.begin(), b.end());
    writeEcdImu((dir / "imu.txt").string(), all);
    n.imu = all.size();
  }
  Reader r(in, config(src.images));
  RecordedFrame f;
  std::vector<ImageStamp> stamps;
  while (r.nextFrame(f)) {
    if (stamps.empty()) fs::create_directory(dir / "images");
    char name[64];
    std::snprintf(name, sizeof name, "images/frame_%08zu.png", stamps.size());
    writeFrame((dir / name).string(), f);
    stamps.push_back({f.t_ns, name});
  }
  if (!stamps.empty()) writeEcdImages((dir / "images.txt").string(), stamps);
  n.frames = stamps.size();
  return n;
}

int runConvert(const std::string& in, const std::string& out, const ConvertSources& src, bool force) {
  if (!fs::exists(in)) {
    std::cerr << "gpeio convert: " << in << ": does not exist\n";
    return 2;
  }
  const FileFormat format = detectFormat(in);
  if (format != FileFormat::Aedat4 && format != FileFormat::Rosbag) {
    std::cerr << "gpeio convert: " << in << ": " << formatName(format)
              << ", not a recording (allowed: AEDAT4 file, ROS1 bag)\n";
    return 2;
  }
  const fs::path dir(out), partial(out + ".partial");
  if (fs::exists(dir) && !force) {
    std::cerr << "gpeio convert: " << out << " exists; pass --force to replace it\n";
    return 2;
  }
  if (fs::exists(partial) && !force) {
    std::cerr << "gpeio convert: " << partial.string() << " exists (an interrupted conversion?); "
              << "pass --force to replace it\n";
    return 2;
  }
  ConvertCounts n;
  try {
    fs::remove_all(partial);
    fs::create_directories(partial);
    n = format == FileFormat::Aedat4
            ? convertWith<Aedat4Reader, Aedat4ReaderConfig>(in, partial, src, &aedat4Config)
            : convertWith<RosbagReader, RosbagReaderConfig>(in, partial, src, &bagConfig);
    commitDirectory(partial.string(), dir.string());  // replaces an old DIR (--force) whole
  } catch (const std::exception& e) {
    std::cerr << "gpeio convert: " << e.what() << "\n";
    std::error_code ec;
    fs::remove_all(partial, ec);
    return 1;
  }
  std::cout << out << ": " << n.events << " events, " << n.imu << " IMU samples, " << n.frames
            << " frames (ECD folder, no calib.txt)\n";
  return 0;
}

}  // namespace

void registerConvert(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "convert", "Write an AEDAT4 recording or a ROS1 bag as an ECD text folder (events.txt, "
                 "imu.txt, images.txt + images/)");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto src = std::make_shared<ConvertSources>();
  auto force = std::make_shared<bool>(false);
  cmd->add_option("recording", *in, "AEDAT4 file or ROS1 bag")->required();
  cmd->add_option("--out", *out, "Output folder (must not exist unless --force)")->required();
  cmd->add_option("--events", src->events, "Events stream id (AEDAT4) or topic (bag); default: the only one");
  cmd->add_option("--imu", src->imu, "IMU stream id (AEDAT4) or topic (bag); default: the only one");
  cmd->add_option("--images", src->images, "Frames stream id (AEDAT4) or topic (bag); default: the only one");
  cmd->add_flag("--force", *force, "Replace an existing output folder");
  cmd->callback([=] { result->exit_code = runConvert(*in, *out, *src, *force); });
}

}  // namespace gpeio::tools
