// The bearings table as the catalog (schema 5): lookup, listing and user additions.
#include <sqlite3.h>

#include "engine/store/database.h"
#include "engine/store/sqlite_util.h"

namespace bdx {

using internal::Stmt;
using internal::Transaction;

namespace {

constexpr const char* kBearingColumns =
    "designation, num_balls, ball_diameter_mm, pitch_diameter_mm, contact_angle_rad, bore_mm, "
    "outside_diameter_mm, width_mm, origin, ring_dimensions_estimated, added_utc, id "
    "FROM bearings ";

// A geometry a user adds: named and valid (InvalidArgument naming the field otherwise).
Status CheckUserGeometry(const BearingGeometry& g) {
  if (g.designation.empty()) return Status::InvalidArgument("designation is empty");
  std::string error;
  if (!g.IsValid(&error)) {
    return Status::InvalidArgument("bearing '" + g.designation + "': " + error);
  }
  return Status::Ok();
}

void ReadBearingRow(const Stmt& st, BearingRecord* out) {
  BearingGeometry& g = out->geometry;
  g.designation = st.Text(0);
  g.num_balls = static_cast<int>(st.Int(1));
  g.ball_diameter_mm = st.Real(2);
  g.pitch_diameter_mm = st.Real(3);
  g.contact_angle_rad = st.Real(4);
  g.bore_mm = st.Real(5);
  g.outside_diameter_mm = st.Real(6);
  g.width_mm = st.Real(7);
  out->builtin = st.Text(8) == "builtin";
  out->ring_dimensions_estimated = st.Int(9) != 0;
  out->added_utc = st.Text(10);
}

}  // namespace

Status Database::GetBearingLocked(std::string_view designation, BearingRecord* out,
                                  int64_t* bearing_id) {
  const std::string d = designation.empty() ? kDefaultBearing : std::string(designation);
  Stmt st(db_, (std::string("SELECT ") + kBearingColumns + "WHERE designation = ?").c_str());
  st.Bind(1, d);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "looking up bearing"));
  if (row) {
    ReadBearingRow(st, out);
    if (bearing_id != nullptr) *bearing_id = st.Int(11);
    return Status::Ok();
  }
  std::string known;
  Stmt all(db_, "SELECT designation FROM bearings ORDER BY origin = 'user', designation");
  BDX_RETURN_IF_ERROR(all.ForEachRow("listing bearings", [&] {
    known += known.empty() ? "" : ", ";
    known += all.Text(0);
  }));
  return Status::NotFound("unknown bearing '" + d +
                          "' (known: " + (known.empty() ? std::string("none") : known) +
                          "; add one with: diagctl bearing add NAME --balls N "
                          "--ball-diameter-mm D --pitch-diameter-mm P)");
}

Status Database::InsertBearingLocked(const BearingRecord& b, int64_t* bearing_id) {
  const BearingGeometry& g = b.geometry;
  Stmt ins(db_,
           "INSERT INTO bearings (designation, num_balls, ball_diameter_mm, pitch_diameter_mm, "
           "contact_angle_rad, bore_mm, outside_diameter_mm, width_mm, origin, "
           "ring_dimensions_estimated, added_utc) VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'user', ?, ?)");
  ins.Bind(1, g.designation);
  ins.Bind(2, g.num_balls);
  ins.Bind(3, g.ball_diameter_mm);
  ins.Bind(4, g.pitch_diameter_mm);
  ins.Bind(5, g.contact_angle_rad);
  ins.Bind(6, g.bore_mm);
  ins.Bind(7, g.outside_diameter_mm);
  ins.Bind(8, g.width_mm);
  ins.Bind(9, b.ring_dimensions_estimated ? 1 : 0);
  ins.Bind(10, UtcNowIso8601());
  BDX_RETURN_IF_ERROR(ins.Run("storing bearing " + g.designation));
  if (bearing_id != nullptr) *bearing_id = sqlite3_last_insert_rowid(db_);
  return Status::Ok();
}

Status Database::BearingIdForBuildLocked(const BearingGeometry& g, int64_t* bearing_id) {
  BearingRecord added;
  added.geometry = g;
  return EnsureBearingLocked(added, bearing_id);
}

Status Database::EnsureBearingLocked(const BearingRecord& bearing, int64_t* bearing_id) {
  const BearingGeometry& g = bearing.geometry;
  BearingRecord stored;
  Status s = GetBearingLocked(g.designation, &stored, bearing_id);
  if (s.code() == Status::Code::kNotFound) return InsertBearingLocked(bearing, bearing_id);
  BDX_RETURN_IF_ERROR(s);
  if (!stored.geometry.SameGeometry(g)) {
    return Status::InvalidArgument("bearing '" + g.designation +
                                   "' is already stored with a different geometry; give a "
                                   "custom geometry its own designation");
  }
  return Status::Ok();
}

Status Database::AddBearing(const BearingRecord& bearing) {
  const BearingGeometry& g = bearing.geometry;
  BDX_RETURN_IF_ERROR(CheckUserGeometry(g));
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BearingRecord existing;
  Status s = GetBearingLocked(g.designation, &existing, nullptr);
  if (s.ok()) {
    return Status::AlreadyExists("bearing '" + existing.geometry.designation + "' already exists" +
                                 (existing.builtin ? " (built in)" : "") +
                                 "; a stored geometry never changes: choose another name");
  }
  if (s.code() != Status::Code::kNotFound) return s;
  BDX_RETURN_IF_ERROR(InsertBearingLocked(bearing, nullptr));
  return tx.Commit();
}

Status Database::EnsureBearing(const BearingRecord& bearing) {
  BDX_RETURN_IF_ERROR(CheckUserGeometry(bearing.geometry));
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BDX_RETURN_IF_ERROR(EnsureBearingLocked(bearing, nullptr));
  return tx.Commit();
}

Status Database::GetBearing(std::string_view designation, BearingRecord* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return GetBearingLocked(designation, out, nullptr);
}

Status Database::ListBearings(std::vector<BearingRecord>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, (std::string("SELECT ") + kBearingColumns +
                "ORDER BY origin = 'user', designation COLLATE NOCASE")
                   .c_str());
  return st.ForEachRow("listing bearings", [&] {
    out->emplace_back();
    ReadBearingRow(st, &out->back());
  });
}

}  // namespace bdx
