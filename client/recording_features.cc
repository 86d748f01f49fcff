#include "client/recording_features.h"

#include <filesystem>
#include <utility>
#include <vector>

#include "client/windowing.h"
#include "engine/dsp/floor_level.h"
#include "engine/dsp/stats.h"
#include "engine/io/signal_file.h"

namespace bdx {

Status ManifestRecordingFeatures(const ManifestEntry& entry, const std::string& data_dir,
                                 const std::string& channel, double window_s,
                                 const BearingGeometry& bearing, FeatureExtractor* fx,
                                 RecordingFeatures* out) {
  *out = RecordingFeatures{};
  ReadOptions read;
  read.channel = channel;
  read.sample_rate_hz = entry.sample_rate_hz;
  Recording rec;
  BDX_RETURN_IF_ERROR(
      ReadSignalFile((std::filesystem::path(data_dir) / entry.file).string(), read, &rec));
  if (!(rec.sample_rate_hz > 0)) rec.sample_rate_hz = entry.sample_rate_hz;
  out->rpm = rec.shaft_speed_rpm > 0 ? rec.shaft_speed_rpm : entry.rpm;
  if (!(out->rpm > 0)) {
    return Status::InvalidArgument(entry.file + ": no shaft speed in the file or the manifest");
  }
  std::vector<FeatureVector> windows;
  std::vector<BandShares> shares;
  std::vector<double> floors, levels;
  Status last = Status::Ok();
  for (const WindowSpan& w : CutWindows(rec.samples_g.size(), rec.sample_rate_hz, window_s)) {
    Features f;
    last = fx->Extract(rec.samples_g.data() + w.start, w.length, rec.sample_rate_hz, out->rpm,
                       bearing, &f);
    if (!last.ok()) {
      ++out->failed_windows;
      continue;
    }
    windows.push_back(ToFeatureVector(f.indices, f.envelope));
    const FeatureExtractor::Trace t = fx->trace();
    double floor = 0;
    if (FloorLevel(t.input, t.input_size, t.sample_rate_hz, {}, &floor).ok())
      floors.push_back(floor);
    levels.push_back(StandardDeviation(t.input, t.input_size));
    BandShares b;
    if (StructuralBandShares(rec.samples_g.data() + w.start, w.length, rec.sample_rate_hz, &b).ok())
      shares.push_back(b);
  }
  out->windows = static_cast<int>(windows.size());
  if (windows.empty()) {
    return (last.ok() ? Status::InvalidArgument("no whole window in the recording") : last)
        .WithContext(entry.file);
  }
  out->median = ColumnMedians(windows.data(), windows.size());
  out->band_share_median = ColumnMedians(shares.data(), shares.size());
  out->floor_median_g = FiniteMedian(std::move(floors));
  out->rms_median_g = FiniteMedian(std::move(levels));
  out->window_features = std::move(windows);
  return Status::Ok();
}

Status ManifestReferenceFault(const ManifestEntry& entry, double rpm, ReferenceFault* out) {
  ReferenceFault r;
  r.name = entry.file;
  r.location = entry.location;
  r.width_mm = entry.width_mm;
  r.depth_mm = entry.depth_mm;
  r.shaft_speed_rpm = rpm;
  BDX_RETURN_IF_ERROR(OuterPositionAngleDeg(entry.outer_position, &r.angle_deg));
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace bdx
