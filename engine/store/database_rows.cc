// Database: operating conditions and the rows of a build.
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "engine/store/database.h"
#include "engine/store/migrations.h"
#include "engine/store/sqlite_util.h"

namespace bdx {

using internal::Exec;
using internal::SqliteError;
using internal::Stmt;
using internal::Transaction;

Status Database::AddCondition(int64_t build_id, double shaft_speed_rpm, double radial_load_n,
                              int64_t* condition_id) {
  if (!std::isfinite(shaft_speed_rpm) || shaft_speed_rpm <= 0) {
    return Status::InvalidArgument("shaft_speed_rpm must be finite and > 0");
  }
  if (!std::isfinite(radial_load_n) || radial_load_n < 0) {
    return Status::InvalidArgument("radial_load_n must be finite and >= 0");
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      "; conditions can only be added while building");
  }
  Stmt ins(db_,
           "INSERT INTO operating_conditions (build_id, shaft_speed_rpm, radial_load_n) "
           "VALUES (?, ?, ?)");
  ins.Bind(1, build_id);
  ins.Bind(2, shaft_speed_rpm);
  ins.Bind(3, radial_load_n);
  BDX_RETURN_IF_ERROR(ins.Run("adding a condition to build " + info.version));
  *condition_id = sqlite3_last_insert_rowid(db_);
  return tx.Commit();
}

Status Database::ListConditions(int64_t build_id, std::vector<ConditionInfo>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return ListConditionsLocked(build_id, out);
}

Status Database::ListConditionsLocked(int64_t build_id, std::vector<ConditionInfo>* out) {
  out->clear();
  Stmt st(db_,
          "SELECT c.id, c.shaft_speed_rpm, c.radial_load_n, "
          "(SELECT count(*) FROM rows r WHERE r.condition_id = c.id) "
          "FROM operating_conditions c WHERE c.build_id = ? "
          "ORDER BY c.shaft_speed_rpm, c.radial_load_n");
  st.Bind(1, build_id);
  return st.ForEachRow("listing conditions", [&] {
    out->push_back({st.Int(0), build_id, st.Real(1), st.Real(2), st.Int(3)});
  });
}

Status Database::InsertRows(int64_t condition_id, const std::vector<RowRecord>& rows) {
  for (size_t i = 0; i < rows.size(); ++i) {
    const RowRecord& r = rows[i];
    const auto idx = r.indices.AsArray();
    const auto env = r.envelope.AsArray();
    for (int k = 0; k < Indices::kCount; ++k) {
      if (!std::isfinite(idx[k]) || !std::isfinite(env[k])) {
        return Status::InvalidArgument("rows[" + std::to_string(i) + "] (grid_index " +
                                       std::to_string(r.grid_index) + ") has a non-finite feature");
      }
    }
    if (!std::isfinite(r.width_mm) || !std::isfinite(r.depth_mm) || r.width_mm < 0 ||
        r.depth_mm < 0) {
      return Status::InvalidArgument("rows[" + std::to_string(i) +
                                     "]: width_mm and depth_mm must be finite and >= 0");
    }
    if (!(r.angle_deg >= 0 && r.angle_deg < 360)) {
      return Status::InvalidArgument("rows[" + std::to_string(i) +
                                     "]: angle_deg must be in [0, 360)");
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  int64_t build_id = 0;
  {
    Stmt st(db_, "SELECT build_id FROM operating_conditions WHERE id = ?");
    st.Bind(1, condition_id);
    bool row = false;
    BDX_RETURN_IF_ERROR(st.Step(&row, "looking up condition"));
    if (!row) return Status::NotFound("condition " + std::to_string(condition_id));
    build_id = st.Int(0);
  }
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      "; rows can only be added while building");
  }
  RangeTable table;
  BDX_RETURN_IF_ERROR(ReadRangeTableLocked(build_id, &table));
  Stmt ins(db_,
           "INSERT INTO rows (condition_id, grid_index, location, width_mm, depth_mm, "
           "range_code, seed, impulse_factor, margin_factor, mean_frequency, "
           "spectral_skewness, spectral_kurtosis, rms_ratio, env_bpfo, env_bpfi, "
           "env_bpfi_sidebands, env_bsf2, env_ftf, env_shaft, defect_angle_deg) "
           "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  BDX_RETURN_IF_ERROR(ins.status());
  for (size_t i = 0; i < rows.size(); ++i) {
    const RowRecord& r = rows[i];
    RangeCode rc;
    if (!table.Find(r.range_code, &rc).ok()) {
      return Status::InvalidArgument("rows[" + std::to_string(i) + "]: range_code " +
                                     std::to_string(r.range_code) +
                                     " is not in the build's range table");
    }
    ins.Reset();
    ins.Bind(1, condition_id);
    ins.Bind(2, r.grid_index);
    ins.Bind(3, LocationToString(r.location));
    ins.Bind(4, r.width_mm);
    ins.Bind(5, r.depth_mm);
    ins.Bind(6, r.range_code);
    ins.Bind(7, static_cast<int64_t>(r.seed));  // bit pattern kept; read back as uint64
    const auto idx = r.indices.AsArray();
    const auto env = r.envelope.AsArray();
    for (int k = 0; k < Indices::kCount; ++k) ins.Bind(8 + k, idx[k]);
    for (int k = 0; k < EnvelopeEvidence::kCount; ++k) ins.Bind(14 + k, env[k]);
    ins.Bind(20, r.angle_deg);
    BDX_RETURN_IF_ERROR(ins.Run("inserting rows[" + std::to_string(i) + "] (grid_index " +
                                std::to_string(r.grid_index) + ")"));
  }
  {
    Stmt touch(db_, "UPDATE builds SET updated_utc = ? WHERE id = ?");
    touch.Bind(1, UtcNowIso8601());
    touch.Bind(2, build_id);
    BDX_RETURN_IF_ERROR(touch.Run("updating build"));
  }
  return tx.Commit();
}

Status Database::ReadRows(int64_t condition_id, std::vector<RowRecord>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return ReadRowsLocked(condition_id, out);
}

Status Database::ReadRowsLocked(int64_t condition_id, std::vector<RowRecord>* out) {
  out->clear();
  Stmt st(db_,
          "SELECT grid_index, location, width_mm, depth_mm, range_code, seed, impulse_factor, "
          "margin_factor, mean_frequency, spectral_skewness, spectral_kurtosis, rms_ratio, "
          "env_bpfo, env_bpfi, env_bpfi_sidebands, env_bsf2, env_ftf, env_shaft, "
          "defect_angle_deg FROM rows WHERE condition_id = ? ORDER BY grid_index");
  st.Bind(1, condition_id);
  return st.ForEachRow("reading rows", [&] {
    RowRecord r;
    r.grid_index = st.Int(0);
    if (!LocationFromString(st.Text(1), &r.location)) {
      return Status::Corruption("row with unknown location '" + st.Text(1) + "'");
    }
    r.width_mm = st.Real(2);
    r.depth_mm = st.Real(3);
    r.range_code = static_cast<int>(st.Int(4));
    r.seed = static_cast<uint64_t>(st.Int(5));
    Indices& x = r.indices;
    x.impulse_factor = st.Real(6);
    x.margin_factor = st.Real(7);
    x.mean_frequency = st.Real(8);
    x.spectral_skewness = st.Real(9);
    x.spectral_kurtosis = st.Real(10);
    x.rms_ratio = st.Real(11);
    EnvelopeEvidence& e = r.envelope;
    e.bpfo = st.Real(12);
    e.bpfi = st.Real(13);
    e.bpfi_sidebands = st.Real(14);
    e.bsf2 = st.Real(15);
    e.ftf = st.Real(16);
    e.shaft = st.Real(17);
    r.angle_deg = st.Real(18);
    out->push_back(r);
    return Status::Ok();
  });
}

Status Database::ListGridIndices(int64_t condition_id, std::vector<int64_t>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, "SELECT grid_index FROM rows WHERE condition_id = ? ORDER BY grid_index");
  st.Bind(1, condition_id);
  return st.ForEachRow("listing grid indices", [&] { out->push_back(st.Int(0)); });
}

}  // namespace bdx
