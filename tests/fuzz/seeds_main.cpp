// comap-fuzz-seeds OUT_DIR: the fuzzers' seed inputs cut from the shipped scan logs
// (sim/logs/*.mcap): the first scan of each log cropped to a few rows and columns (small
// inputs keep the fuzzers fast), as CDR (OUT/fuzz_scan_cdr/seeds) and as small MCAP logs,
// chunked with zstd and uncompressed (OUT/fuzz_mcap_reader/seeds), and a small stereo frame
// (OUT/fuzz_stereo_cdr/seeds).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "camera/stereo_frame.h"
#include "dds/cdr_log.h"
#include "dds/scan_convert.h"
#include "dds/stereo_convert.h"
#include "log/mcap_writer.h"
#include "scan.h"
#include "stereo.h"

namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// Rows [r0, r0+rows) and columns [c0, c0+cols) of the image, everything per pixel kept.
comap::scan::ScanRecord crop(comap::scan::ScanRecord s, int rows, int cols) {
  const auto& im = s.image;
  rows = std::min(rows, im.rows);
  cols = std::min(cols, im.cols);
  const int r0 = (im.rows - rows) / 2, c0 = (im.cols - cols) / 2;
  comap::range::RangeImage out;
  out.rows = rows;
  out.cols = cols;
  out.beam_angles.assign(im.beam_angles.begin() + c0, im.beam_angles.begin() + c0 + cols);
  out.row_angles.assign(im.row_angles.begin() + r0, im.row_angles.begin() + r0 + rows);
  for (int r = r0; r < r0 + rows; ++r)
    for (int c = c0; c < c0 + cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * im.cols + c;
      out.ranges.push_back(im.ranges[i]);
      if (!im.intensities.empty()) out.intensities.push_back(im.intensities[i]);
      if (!im.colour_seen.empty()) {
        out.colour_seen.push_back(im.colour_seen[i]);
        for (int k = 0; k < 3; ++k) out.colours_rgb.push_back(im.colours_rgb[3 * i + k]);
      }
    }
  s.image = std::move(out);
  if (s.features.size() > 2) s.features.resize(2);
  return s;
}

std::vector<std::uint8_t> cdr_of(const comap::scan::ScanRecord& s) {
  const comap::dds::WireScan wire(s);
  return comap::dds::encode_cdr(&wire.msg(), &comap_msg_Scan_desc);
}

void write_log(const fs::path& path, const std::vector<comap::scan::ScanRecord>& scans,
               comap::log::McapCompression compression) {
  comap::log::McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = 256;  // several chunks, and message indexes between them
  comap::log::McapWriter writer(path.string(), options);
  const auto schema = writer.add_schema("comap::msg::Scan", "omgidl", "module comap {};");
  const auto channel = writer.add_channel(schema, "comap/scan", "cdr");
  std::uint32_t seq = 0;
  for (const auto& s : scans) {
    const auto bytes = cdr_of(s);
    const auto stamp = static_cast<std::uint64_t>(comap::to_nanoseconds(s.stamp));
    writer.write(channel, seq++, stamp, stamp, bytes.data(), bytes.size());
  }
  writer.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: comap-fuzz-seeds OUT_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path logs = fs::path(COMAP_SOURCE_ROOT) / "sim" / "logs";
  try {
    std::vector<comap::scan::ScanRecord> crops;
    for (const char* robot : {"rosi-1", "rosi-2", "rosi-3"}) {
      const fs::path log = logs / (std::string(robot) + ".mcap");
      if (!fs::exists(log)) continue;
      comap::dds::CdrLogReader<comap_msg_Scan> reader(log.string());
      for (int k = 0; k < 2; ++k) {
        const auto sample = reader.next();
        if (!sample) break;
        crops.push_back(crop(comap::dds::from_wire(*sample), 3, 6));
      }
    }
    if (crops.empty()) throw std::runtime_error("no scan in " + logs.string());
    const fs::path scan_seeds = out / "fuzz_scan_cdr" / "seeds";
    for (std::size_t i = 0; i < crops.size(); ++i) {
      write_file(scan_seeds / ("scan-" + std::to_string(i) + ".cdr"), cdr_of(crops[i]));
      comap::scan::ScanRecord bare = crops[i];
      bare.mesh_recipe.reset();
      bare.image.colours_rgb.clear();
      bare.image.colour_seen.clear();
      write_file(scan_seeds / ("scan-" + std::to_string(i) + "-bare.cdr"), cdr_of(bare));
    }
    const fs::path mcap_seeds = out / "fuzz_mcap_reader" / "seeds";
    fs::create_directories(mcap_seeds);
    const std::vector<comap::scan::ScanRecord> two(
        crops.begin(), crops.begin() + std::min<std::size_t>(2, crops.size()));
    write_log(mcap_seeds / "zstd.mcap", two, comap::log::McapCompression::kZstd);
    write_log(mcap_seeds / "plain.mcap", two, comap::log::McapCompression::kNone);

    comap::camera::StereoFrame frame;
    frame.left = cv::Mat(3, 4, CV_8UC3, cv::Scalar(10, 20, 30));
    frame.right = cv::Mat(3, 4, CV_8UC3, cv::Scalar(40, 50, 60));
    frame.camera.fx = frame.camera.fy = 500.0;
    frame.camera.cx = 2.0;
    frame.camera.cy = 1.5;
    frame.camera.baseline = 0.12;
    frame.camera.width = 4;
    frame.camera.height = 3;
    frame.seq = 7;
    const comap::dds::WireStereoFrame wire(frame, "master");
    write_file(out / "fuzz_stereo_cdr" / "seeds" / "frame.cdr",
               comap::dds::encode_cdr(&wire.msg(), &comap_msg_StereoFrame_desc));
    write_file(scan_seeds / "generated.stamp", {});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-fuzz-seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
