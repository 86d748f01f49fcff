#include "engine/build/build_plan.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace bdx {
namespace internal {
namespace {

// SplitMix64: a well-mixed 64-bit hash, for per-row seeds independent of task order.
uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t RowSeed(uint64_t base, size_t condition, int64_t grid_index) {
  return Mix(Mix(Mix(base) ^ static_cast<uint64_t>(condition)) ^ static_cast<uint64_t>(grid_index));
}

std::string Num(double v) { return SpecNumber(v); }

}  // namespace

std::vector<RowRecord> GridOf(const BuildSpec& spec, size_t condition) {
  std::vector<RowRecord> out;
  int64_t g = 0;
  for (int h = 0; h < spec.healthy_rows; ++h) {
    RowRecord r;
    r.grid_index = g++;
    r.location = Location::kNone;
    out.push_back(r);
  }
  const std::vector<double> widths = spec.widths.Values();
  for (Location loc : spec.locations) {
    // Outer pits at each position; inner and ball pits turn with their ring or ball, so their
    // start phase is not an axis.
    const std::vector<double> angles =
        loc == Location::kOuterRace ? spec.OuterAngles() : std::vector<double>{0.0};
    for (double angle : angles) {
      for (double w : widths) {
        RowRecord r;
        r.grid_index = g++;
        r.location = loc;
        r.width_mm = w;
        r.depth_mm = spec.depth_mm;
        // The stored position: [0, 360) (a single defect_angle_deg may be given as -90).
        if (loc == Location::kOuterRace) r.angle_deg = std::fmod(std::fmod(angle, 360) + 360, 360);
        RangeCode rc;
        if (spec.range_table.CodeForWidth(w, &rc).ok()) r.range_code = rc.code;
        out.push_back(r);
      }
    }
  }
  for (RowRecord& r : out) r.seed = RowSeed(spec.seed, condition, r.grid_index);
  return out;
}

Status PendingTasks(Database* db, const BuildInfo& info, const BuildSpec& spec,
                    const GeneratorOptions& options, std::vector<Task>* pending) {
  const int64_t build_id = info.id;
  std::vector<ConditionInfo> conds;
  BDX_RETURN_IF_ERROR(db->ListConditions(build_id, &conds));

  // Every point not yet committed.
  for (size_t ci = 0; ci < spec.shaft_speeds_rpm.size(); ++ci) {
    const double rpm = spec.shaft_speeds_rpm[ci];
    auto it = std::find_if(conds.begin(), conds.end(), [&](const ConditionInfo& c) {
      return c.shaft_speed_rpm == rpm && c.radial_load_n == spec.radial_load_n;
    });
    if (it == conds.end()) {
      return Status::Corruption("build " + info.version + " lacks its condition at " + Num(rpm) +
                                " rpm");
    }
    std::vector<int64_t> done;
    BDX_RETURN_IF_ERROR(db->ListGridIndices(it->id, &done));
    const std::set<int64_t> done_set(done.begin(), done.end());
    for (RowRecord& r : GridOf(spec, ci)) {
      if (r.grid_index % options.shard_count != options.shard_index) continue;
      if (done_set.count(r.grid_index)) continue;
      pending->push_back({ci, it->id, r});
    }
  }
  return Status::Ok();
}

SimulationRequest RowRequest(const BuildInfo& info, const BuildSpec& spec, const Task& task) {
  SimulationRequest req;
  req.bearing = info.bearing;
  req.shaft_speed_rpm = spec.shaft_speeds_rpm[task.condition];
  req.radial_load_n = spec.radial_load_n;
  if (task.row.location != Location::kNone) {
    DefectSpec d;
    d.location = task.row.location;
    d.width_mm = task.row.width_mm;
    d.depth_mm = task.row.depth_mm;
    d.angle_deg =
        task.row.location == Location::kOuterRace ? task.row.angle_deg : spec.defect_angle_deg;
    req.defects.push_back(d);
  }
  req.duration_s = spec.duration_s;
  req.sample_rate_hz = spec.sample_rate_hz;
  req.noise_g_rms = spec.noise_g_rms;
  req.noise_ar = spec.noise_ar;
  req.seed = task.row.seed;
  return req;
}

}  // namespace internal
}  // namespace bdx
