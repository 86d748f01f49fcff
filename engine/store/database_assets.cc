// Database: assets (per-machine healthy baselines) and their diagnosis history.
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "engine/store/database.h"
#include "engine/store/sqlite_util.h"

namespace bdx {

using internal::Stmt;
using internal::Transaction;

namespace {

constexpr const char* kAssetColumns =
    "id, bearing, database_version, sample_rate_hz, shaft_speed_rpm, window_s, windows, "
    "ar_coefficients, detection_kurtosis, envelope_line_min_ratio, created_utc, flagged_windows "
    "FROM assets ";

// a_1 … a_p, space-separated, each with 17 significant digits (an exact round trip).
std::string CoefficientsText(const std::vector<double>& a) {
  std::string text;
  char buf[32];
  for (double v : a) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    if (!text.empty()) text += ' ';
    text += buf;
  }
  return text;
}

Status ParseCoefficients(const std::string& text, const std::string& asset_id,
                         std::vector<double>* out) {
  out->clear();
  std::istringstream in(text);
  for (double v; in >> v;) out->push_back(v);
  if (!in.eof() || out->empty()) {
    return Status::Corruption("asset '" + asset_id + "': ar_coefficients is not a list of numbers");
  }
  return Status::Ok();
}

void ReadAssetRow(const Stmt& st, AssetBaseline* out) {
  out->asset_id = st.Text(0);
  out->bearing = st.Text(1);
  out->database_version = st.Text(2);
  out->sample_rate_hz = st.Real(3);
  out->shaft_speed_rpm = st.Real(4);
  out->window_s = st.Real(5);
  out->windows = static_cast<int>(st.Int(6));
  out->detection_kurtosis = st.Real(8);
  out->envelope_line_min_ratio = st.Real(9);
  out->created_utc = st.Text(10);
  out->flagged_windows = static_cast<int>(st.Int(11));
}

Status CheckBaseline(const AssetBaseline& b) {
  if (b.asset_id.empty()) return Status::InvalidArgument("asset id is empty");
  if (b.ar_coefficients.empty()) return Status::InvalidArgument("ar_coefficients is empty");
  for (double v : b.ar_coefficients) {
    if (!std::isfinite(v)) return Status::InvalidArgument("ar_coefficients is not finite");
  }
  const struct {
    const char* name;
    double value;
  } scalars[] = {{"sample_rate_hz", b.sample_rate_hz},
                 {"shaft_speed_rpm", b.shaft_speed_rpm},
                 {"window_s", b.window_s},
                 {"detection_kurtosis", b.detection_kurtosis},
                 {"envelope_line_min_ratio", b.envelope_line_min_ratio}};
  for (const auto& s : scalars) {
    if (!std::isfinite(s.value))
      return Status::InvalidArgument(std::string(s.name) + " is not finite");
  }
  for (int k = 0; k < kBaselineFeatureCount; ++k) {
    const FeatureSpread& f = b.features[k];
    if (!std::isfinite(f.median) || !std::isfinite(f.mad) || !std::isfinite(f.p99)) {
      return Status::InvalidArgument(std::string("feature ") + BaselineFeatureNames()[k] +
                                     " is not finite");
    }
  }
  return Status::Ok();
}

void ReadHistoryRow(const Stmt& st, AssetHistoryEntry* e) {
  e->id = st.Int(0);
  e->asset_id = st.Text(1);
  e->time_utc = st.Text(2);
  if (!LocationFromString(st.Text(3), &e->location)) e->location = Location::kNone;
  e->range_code = static_cast<int>(st.Int(4));
  e->width_mm = st.Real(5);
  e->confidence = st.Real(6);
  e->rms_g = st.Real(7);
  e->database_version = st.Text(8);
}

Status NotRegistered(const std::string& asset_id) {
  return Status::NotFound("asset '" + asset_id + "' is not registered (diagctl asset register " +
                          asset_id + " --bearing B --baseline FILE)");
}

}  // namespace

Status Database::RegisterAsset(const AssetBaseline& b) {
  BDX_RETURN_IF_ERROR(CheckBaseline(b));
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  {
    Stmt exists(db_, "SELECT 1 FROM assets WHERE id = ?");
    exists.Bind(1, b.asset_id);
    bool row = false;
    BDX_RETURN_IF_ERROR(exists.Step(&row, "looking up the asset"));
    if (row) {
      return Status::AlreadyExists("asset '" + b.asset_id +
                                   "' is registered already (choose another id)");
    }
  }
  Stmt st(db_,
          "INSERT INTO assets (id, bearing, database_version, sample_rate_hz, shaft_speed_rpm, "
          "window_s, windows, ar_coefficients, detection_kurtosis, envelope_line_min_ratio, "
          "created_utc, flagged_windows) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st.Bind(1, b.asset_id);
  st.Bind(2, b.bearing);
  st.Bind(3, b.database_version);
  st.Bind(4, b.sample_rate_hz);
  st.Bind(5, b.shaft_speed_rpm);
  st.Bind(6, b.window_s);
  st.Bind(7, b.windows);
  st.Bind(8, CoefficientsText(b.ar_coefficients));
  st.Bind(9, b.detection_kurtosis);
  st.Bind(10, b.envelope_line_min_ratio);
  st.Bind(11, UtcNowIso8601());
  st.Bind(12, b.flagged_windows);
  BDX_RETURN_IF_ERROR(st.Run("registering the asset"));
  Stmt feature(db_,
               "INSERT INTO asset_features (asset_id, feature, median, mad, p99) "
               "VALUES (?, ?, ?, ?, ?)");
  for (int k = 0; k < kBaselineFeatureCount; ++k) {
    feature.Reset();
    feature.Bind(1, b.asset_id);
    feature.Bind(2, std::string_view(BaselineFeatureNames()[k]));
    feature.Bind(3, b.features[k].median);
    feature.Bind(4, b.features[k].mad);
    feature.Bind(5, b.features[k].p99);
    BDX_RETURN_IF_ERROR(feature.Run("storing the asset's features"));
  }
  return tx.Commit();
}

Status Database::GetAssetLocked(const std::string& asset_id, AssetBaseline* out) {
  Stmt st(db_, (std::string("SELECT ") + kAssetColumns + "WHERE id = ?").c_str());
  st.Bind(1, asset_id);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading the asset"));
  if (!row) return NotRegistered(asset_id);
  *out = AssetBaseline();
  ReadAssetRow(st, out);
  BDX_RETURN_IF_ERROR(ParseCoefficients(st.Text(7), asset_id, &out->ar_coefficients));
  Stmt f(db_, "SELECT feature, median, mad, p99 FROM asset_features WHERE asset_id = ?");
  f.Bind(1, asset_id);
  int found = 0;
  BDX_RETURN_IF_ERROR(f.ForEachRow("reading the asset's features", [&] {
    const std::string name = f.Text(0);
    for (int k = 0; k < kBaselineFeatureCount; ++k) {
      if (name != BaselineFeatureNames()[k]) continue;
      out->features[k] = {f.Real(1), f.Real(2), f.Real(3)};
      ++found;
    }
  }));
  if (found != kBaselineFeatureCount) {
    return Status::Corruption("asset '" + asset_id + "' has " + std::to_string(found) + " of " +
                              std::to_string(kBaselineFeatureCount) + " baseline features");
  }
  return Status::Ok();
}

Status Database::GetAsset(const std::string& asset_id, AssetBaseline* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return GetAssetLocked(asset_id, out);
}

Status Database::ListAssets(std::vector<AssetBaseline>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  std::vector<std::string> ids;
  Stmt st(db_, "SELECT id FROM assets ORDER BY id");
  BDX_RETURN_IF_ERROR(st.ForEachRow("listing assets", [&] { ids.push_back(st.Text(0)); }));
  for (const std::string& id : ids) {
    BDX_RETURN_IF_ERROR(GetAssetLocked(id, &out->emplace_back()));
  }
  return Status::Ok();
}

Status Database::AppendAssetHistory(const std::vector<AssetHistoryEntry>& entries,
                                    int keep_per_asset) {
  if (keep_per_asset < 1) return Status::InvalidArgument("keep_per_asset must be >= 1");
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  Stmt insert(db_,
              "INSERT INTO asset_history (asset_id, time_utc, location, range_code, width_mm, "
              "confidence, rms_g, database_version) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  std::set<std::string> touched;
  for (const AssetHistoryEntry& e : entries) {
    insert.Reset();
    insert.Bind(1, e.asset_id);
    insert.Bind(2, e.time_utc);
    insert.Bind(3, LocationToString(e.location));
    insert.Bind(4, e.range_code);
    insert.Bind(5, e.width_mm);
    insert.Bind(6, e.confidence);
    insert.Bind(7, e.rms_g);
    insert.Bind(8, e.database_version);
    BDX_RETURN_IF_ERROR(insert.Run("appending to the asset history"));
    touched.insert(e.asset_id);
  }
  // Everything older than the asset's keep_per_asset-th newest entry.
  Stmt prune(db_,
             "DELETE FROM asset_history WHERE asset_id = ?1 AND id < (SELECT id FROM "
             "asset_history WHERE asset_id = ?1 ORDER BY id DESC LIMIT 1 OFFSET ?2)");
  for (const std::string& id : touched) {
    prune.Reset();
    prune.Bind(1, id);
    prune.Bind(2, keep_per_asset - 1);
    BDX_RETURN_IF_ERROR(prune.Run("pruning the asset history"));
  }
  return tx.Commit();
}

Status Database::ReadAssetHistory(const std::string& asset_id, int limit,
                                  std::vector<AssetHistoryEntry>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  AssetBaseline unused;
  BDX_RETURN_IF_ERROR(GetAssetLocked(asset_id, &unused));
  Stmt st(db_,
          "SELECT id, asset_id, time_utc, location, range_code, width_mm, confidence, rms_g, "
          "database_version FROM (SELECT * FROM asset_history WHERE asset_id = ? ORDER BY id "
          "DESC LIMIT ?) ORDER BY id");
  st.Bind(1, asset_id);
  st.Bind(2, limit > 0 ? static_cast<int64_t>(limit) : int64_t{-1});
  return st.ForEachRow("reading the asset history",
                       [&] { ReadHistoryRow(st, &out->emplace_back()); });
}

}  // namespace bdx
