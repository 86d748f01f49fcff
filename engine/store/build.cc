#include "engine/store/build.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/store/rows_checksum.h"

namespace bdx {

size_t Build::row_count() const {
  size_t n = 0;
  for (const ConditionRows& c : conditions_) n += c.size();
  return n;
}

std::vector<double> Build::OuterPositionsDeg() const {
  std::vector<double> positions;
  for (const ConditionRows& c : conditions_) {
    for (size_t i = 0; i < c.size(); ++i) {
      if (c.location[i] == Location::kOuterRace) positions.push_back(c.angle_deg[i]);
    }
  }
  std::sort(positions.begin(), positions.end());
  positions.erase(std::unique(positions.begin(), positions.end()), positions.end());
  return positions;
}

Status Build::FromParts(BuildInfo info, RangeTable range_table,
                        std::vector<ConditionRows> conditions, std::shared_ptr<const Build>* out) {
  std::string error;
  if (!range_table.IsValid(&error)) return Status::InvalidArgument(error);
  for (size_t c = 0; c < conditions.size(); ++c) {
    ConditionRows& cr = conditions[c];
    const size_t n = cr.size();
    if (cr.angle_deg.empty()) cr.angle_deg.assign(n, 0.0);
    const std::string who = "conditions[" + std::to_string(c) + "]";
    if (cr.features.size() != n * kRowFeatureCount || cr.width_mm.size() != n ||
        cr.depth_mm.size() != n || cr.angle_deg.size() != n || cr.range_code.size() != n ||
        cr.grid_index.size() != n) {
      return Status::InvalidArgument(who + ": row arrays disagree in size");
    }
    if (!std::isfinite(cr.condition.shaft_speed_rpm) || cr.condition.shaft_speed_rpm <= 0) {
      return Status::InvalidArgument(who + ": shaft_speed_rpm must be finite and > 0");
    }
    for (size_t i = 0; i < cr.features.size(); ++i) {
      if (!std::isfinite(cr.features[i])) {
        return Status::InvalidArgument(who + ": row " + std::to_string(i / kRowFeatureCount) +
                                       " has a non-finite feature");
      }
    }
    for (size_t i = 0; i < n; ++i) {
      RangeCode rc;
      if (!range_table.Find(cr.range_code[i], &rc).ok()) {
        return Status::InvalidArgument(who + ": row " + std::to_string(i) + " has range code " +
                                       std::to_string(cr.range_code[i]) +
                                       " that the range table lacks");
      }
    }
  }
  std::sort(conditions.begin(), conditions.end(),
            [](const ConditionRows& a, const ConditionRows& b) {
              return std::tie(a.condition.shaft_speed_rpm, a.condition.radial_load_n) <
                     std::tie(b.condition.shaft_speed_rpm, b.condition.radial_load_n);
            });
  std::shared_ptr<Build> b(new Build());
  b->info_ = std::move(info);
  b->range_table_ = std::move(range_table);
  b->conditions_ = std::move(conditions);
  *out = std::move(b);
  return Status::Ok();
}

namespace {

Status LoadInfo(Database* db, const BuildInfo& info, std::shared_ptr<const Build>* out) {
  if (info.state != BuildState::kComplete) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      "; only a complete build can be served");
  }
  RangeTable table;
  BDX_RETURN_IF_ERROR(db->ReadRangeTable(info.id, &table));
  std::vector<ConditionInfo> conds;
  BDX_RETURN_IF_ERROR(db->ListConditions(info.id, &conds));
  std::vector<ConditionRows> parts;
  parts.reserve(conds.size());
  std::vector<RowRecord> rows;
  RowsChecksum checksum;  // of what is loaded, against the one sealed at completion
  for (const ConditionInfo& c : conds) {
    BDX_RETURN_IF_ERROR(db->ReadRows(c.id, &rows));
    checksum.AddCondition(c);
    for (const RowRecord& r : rows) checksum.AddRow(r);
    ConditionRows cr;
    cr.condition = c;
    cr.features.reserve(rows.size() * kRowFeatureCount);
    for (const RowRecord& r : rows) {
      const FeatureVector v = ToFeatureVector(r.indices, r.envelope);
      cr.features.insert(cr.features.end(), v.begin(), v.end());
      cr.location.push_back(r.location);
      cr.width_mm.push_back(r.width_mm);
      cr.depth_mm.push_back(r.depth_mm);
      cr.angle_deg.push_back(r.angle_deg);
      cr.range_code.push_back(r.range_code);
      cr.grid_index.push_back(r.grid_index);
    }
    parts.push_back(std::move(cr));
  }
  if (info.rows_checksum.empty() || checksum.Hex() != info.rows_checksum) {
    return Status::Corruption(
        "build " + info.version + ": its rows do not match the checksum sealed when it was built" +
        " (stored '" + info.rows_checksum + "', computed '" + checksum.Hex() +
        "'): the file was damaged or edited; the build is not served (delete it, or rebuild it)");
  }
  Status s = Build::FromParts(info, std::move(table), std::move(parts), out);
  if (!s.ok()) return Status::Corruption("build " + info.version + ": " + s.message());
  return Status::Ok();
}

}  // namespace

Status Build::LoadVersion(Database* db, const std::string& version,
                          std::shared_ptr<const Build>* out) {
  BuildInfo info;
  BDX_RETURN_IF_ERROR(db->GetBuildByVersion(version, &info));
  return LoadInfo(db, info, out);
}

Status Build::LoadActive(Database* db, const std::string& designation,
                         std::shared_ptr<const Build>* out) {
  BuildInfo info;
  BDX_RETURN_IF_ERROR(db->GetActiveBuild(designation, &info));
  return LoadInfo(db, info, out);
}

}  // namespace bdx
