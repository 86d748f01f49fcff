#include "server/database_registry.h"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/store/build.h"

namespace bdx {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Status FsyncPath(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return Status::IoError(path + ": open for fsync: " + std::strerror(errno));
  int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) return Status::IoError(path + ": fsync: " + std::strerror(errno));
  return Status::Ok();
}

}  // namespace

Status EnsureDatabaseFile(const std::string& db_path, const std::string& default_db_path,
                          bool* copied) {
  namespace fs = std::filesystem;
  *copied = false;
  std::error_code ec;
  // An empty file holds nothing to lose (e.g. made by `touch` or a volume mount): treat it as
  // missing, so the server starts with the default database instead of an empty schema.
  const bool empty_file = fs::is_regular_file(db_path, ec) && fs::file_size(db_path, ec) == 0;
  if (fs::exists(db_path, ec) && !empty_file) return Status::Ok();
  if (default_db_path.empty() || !fs::is_regular_file(default_db_path, ec)) {
    return Status::NotFound(
        "--db " + db_path + " does not exist and the default database (" +
        (default_db_path.empty() ? std::string("none configured") : default_db_path) +
        ") to create it from is missing; pass --default-db PATH");
  }
  fs::path target(db_path);
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) {
      return Status::IoError("cannot create folder " + target.parent_path().string() + ": " +
                             ec.message());
    }
  }
  // Copy to a sibling, flush, then rename: a crash leaves either no file or the whole file.
  const std::string tmp = db_path + ".tmp." + std::to_string(::getpid());
  fs::copy_file(default_db_path, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Status::IoError("cannot copy " + default_db_path + " to " + tmp + ": " + ec.message());
  }
  Status s = FsyncPath(tmp);
  if (!s.ok()) {
    fs::remove(tmp, ec);
    return s;
  }
  if (::rename(tmp.c_str(), db_path.c_str()) != 0) {
    std::string err = std::strerror(errno);
    fs::remove(tmp, ec);
    return Status::IoError("cannot rename " + tmp + " to " + db_path + ": " + err);
  }
  *copied = true;
  return Status::Ok();
}

Status DatabaseRegistry::Open(const std::string& path, bool read_only,
                              std::unique_ptr<DatabaseRegistry>* out) {
  DatabaseOptions options;
  options.create_if_missing = false;
  options.read_only = read_only;
  std::unique_ptr<Database> db;
  BDX_RETURN_IF_ERROR(Database::Open(path, options, &db));
  out->reset(new DatabaseRegistry(std::move(db)));
  return Status::Ok();
}

Status DatabaseRegistry::ReloadActive() {
  std::vector<BuildInfo> builds;
  BDX_RETURN_IF_ERROR(db_->ListBuilds(&builds));
  std::map<std::string, std::shared_ptr<const Matcher>> fresh;
  Status first_error;
  for (const BuildInfo& info : builds) {
    if (!info.active) continue;
    const std::string key = Lower(info.bearing.designation);
    {
      // Keep the loaded matcher when the active version has not changed.
      std::lock_guard<std::mutex> lock(mu_);
      auto it = active_.find(key);
      if (it != active_.end() && it->second->build().version() == info.version) {
        fresh[key] = it->second;
        continue;
      }
    }
    std::shared_ptr<const Build> build;
    Status s = Build::LoadVersion(db_.get(), info.version, &build);
    if (!s.ok()) {
      if (first_error.ok()) first_error = s;
      continue;
    }
    fresh[key] = std::make_shared<const Matcher>(build);
  }
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& [key, m] : active_) {
    if (!fresh.count(key) && !first_error.ok()) fresh[key] = m;  // keep on error
  }
  active_.swap(fresh);
  for (auto& [key, m] : active_) by_version_[m->build().version()] = m;
  return first_error;
}

Status DatabaseRegistry::ResolveBearing(const std::string& designation,
                                        std::string* canonical) const {
  const std::string wanted = designation.empty() ? kDefaultBearing : designation;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = active_.find(Lower(wanted));
    if (it != active_.end()) {
      *canonical = it->second->build().bearing().designation;
      return Status::Ok();
    }
  }
  BearingRecord stored;
  Status s = db_->GetBearing(wanted, &stored);
  if (s.code() == Status::Code::kNotFound) {
    return Status::NotFound("window.bearing '" + wanted + "' is unknown: " + s.message());
  }
  BDX_RETURN_IF_ERROR(s);
  *canonical = stored.geometry.designation;
  return Status::Ok();
}

Status DatabaseRegistry::Active(const std::string& designation,
                                std::shared_ptr<const Matcher>* out) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = active_.find(Lower(designation));
  if (it == active_.end()) {
    return Status::FailedPrecondition(
        "bearing " + designation +
        " has no active database build; build one with: diagctl db regenerate --bearing " +
        designation + " --widths START:STOP:STEP --rpm R --wait");
  }
  *out = it->second;
  return Status::Ok();
}

Status DatabaseRegistry::ByVersion(const std::string& version,
                                   std::shared_ptr<const Matcher>* out) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = by_version_.find(version);
    if (it != by_version_.end()) {
      *out = it->second;
      return Status::Ok();
    }
  }
  std::shared_ptr<const Build> build;
  Status s = Build::LoadVersion(db_.get(), version, &build);
  if (!s.ok()) {
    if (s.code() == Status::Code::kNotFound) {
      return Status::NotFound("database_version '" + version + "' is unknown: " + s.message());
    }
    return s;
  }
  auto matcher = std::make_shared<const Matcher>(build);
  std::lock_guard<std::mutex> lock(mu_);
  auto [it, inserted] = by_version_.emplace(version, matcher);
  *out = it->second;  // another thread may have loaded it meanwhile: use the first
  return Status::Ok();
}

std::vector<std::shared_ptr<const Matcher>> DatabaseRegistry::ActiveMatchers() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::shared_ptr<const Matcher>> out;
  for (auto& [key, m] : active_) out.push_back(m);
  return out;
}

bool DatabaseRegistry::HasActive() const {
  std::lock_guard<std::mutex> lock(mu_);
  return !active_.empty();
}

}  // namespace bdx
