// bdx_make_default_db: builds the small damage-index database that ships with the project
// (deploy/default.db) with the build generator, the real simulator and the real feature chain.
//
//   bdx_make_default_db --out deploy/default.db [--widths 0.05:0.7:0.05]
//       [--rpm 1797,1772,1750,1730] [--locations inner,outer,ball] [--depth-mm 0.2794]
//       [--duration-s 1] [--fs 12000] [--load-n 0] [--noise-g 0.072] [--healthy 4] [--seed 1]
//       [--threads N] [--version V] [--force]
//
// The database is written to a temporary file beside --out and renamed over it only when the
// build is complete, so --out is never a half-built database.
#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/db/build_generator.h"
#include "engine/db/database.h"

namespace {

void Usage() {
  std::fprintf(stderr,
               "usage: bdx_make_default_db --out FILE [--widths START:STOP:STEP] "
               "[--rpm R1,R2,...]\n"
               "         [--locations inner,outer,ball] [--depth-mm MM] [--duration-s S] "
               "[--fs HZ]\n"
               "         [--load-n N] [--noise-g G] [--healthy N] [--seed N] [--threads N]\n"
               "         [--version V] [--force]\n"
               "defaults: --widths 0.05:0.7:0.05 --rpm 1797,1772,1750,1730 "
               "--locations inner,outer,ball\n"
               "          --depth-mm 0.2794 --duration-s 1 --fs 12000 --load-n 0 "
               "--noise-g 0.072 --healthy 4 --seed 1\n"
               "regenerate the shipped database (≈ 1.5 min CPU per 184 rows):\n"
               "  bdx_make_default_db --out deploy/default.db --force\n");
}

bool ParseDouble(const std::string& s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

}  // namespace

// Sensor/background noise added to every simulated row, g RMS. Fitted on healthy data only:
// the CWRU normal baseline (file 97, drive end, 1796 rpm) has 0.0729 g RMS, the simulated
// healthy 6205-2RS at 1797 rpm 0.0088 g; their difference in quadrature, 0.072 g, is taken as
// noise the model does not produce.
constexpr double kDefaultNoiseGRms = 0.072;
constexpr const char* kDefaultCalibrationJson =
    R"({"noise_g_rms":0.072,"noise_fit":"sqrt(0.0729^2 - 0.0088^2) g: CWRU normal baseline )"
    R"(X097_DE_time RMS vs simulated healthy RMS; healthy data only"})";

int main(int argc, char** argv) {
  bdx::BuildSpec spec;
  spec.noise_g_rms = kDefaultNoiseGRms;
  spec.healthy_rows = 4;
  spec.calibration_json = kDefaultCalibrationJson;
  std::string out_path;
  bool force = false;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      *v = argv[++i];
    };
    auto number = [&](double* d) {
      std::string v;
      value(&v);
      if (!ParseDouble(v, d)) {
        std::fprintf(stderr, "%s: '%s' is not a number\n", a.c_str(), v.c_str());
        std::exit(2);
      }
    };
    std::string v;
    double d = 0;
    if (a == "--out") {
      value(&out_path);
    } else if (a == "--widths") {
      value(&v);
      bdx::Status s = bdx::WidthGrid::Parse(v, &spec.widths);
      if (!s.ok()) {
        std::fprintf(stderr, "--widths: %s\n", s.message().c_str());
        return 2;
      }
    } else if (a == "--rpm") {
      value(&v);
      spec.shaft_speeds_rpm.clear();
      for (const std::string& r : Split(v, ',')) {
        if (!ParseDouble(r, &d)) {
          std::fprintf(stderr, "--rpm: '%s' is not a number\n", r.c_str());
          return 2;
        }
        spec.shaft_speeds_rpm.push_back(d);
      }
    } else if (a == "--locations") {
      value(&v);
      spec.locations.clear();
      for (const std::string& l : Split(v, ',')) {
        bdx::Location loc;
        if (!bdx::LocationFromString(l, &loc) || loc == bdx::Location::kNone) {
          std::fprintf(stderr, "--locations: '%s' is not inner, outer or ball\n", l.c_str());
          return 2;
        }
        spec.locations.push_back(loc);
      }
    } else if (a == "--depth-mm") {
      number(&spec.depth_mm);
    } else if (a == "--duration-s") {
      number(&spec.duration_s);
    } else if (a == "--fs") {
      number(&spec.sample_rate_hz);
    } else if (a == "--load-n") {
      number(&spec.radial_load_n);
    } else if (a == "--noise-g") {
      number(&spec.noise_g_rms);
      if (spec.noise_g_rms != kDefaultNoiseGRms) spec.calibration_json = "{}";
    } else if (a == "--healthy") {
      number(&d);
      spec.healthy_rows = static_cast<int>(d);
    } else if (a == "--seed") {
      number(&d);
      spec.seed = static_cast<uint64_t>(d);
    } else if (a == "--threads") {
      number(&d);
      threads = static_cast<int>(d);
    } else if (a == "--version") {
      value(&spec.version);
    } else if (a == "--force") {
      force = true;
    } else if (a == "--help" || a == "-h") {
      Usage();
      return 0;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      Usage();
      return 2;
    }
  }
  if (out_path.empty()) {
    Usage();
    return 2;
  }
  namespace fs = std::filesystem;
  if (fs::exists(out_path) && !force) {
    std::fprintf(stderr, "%s exists; pass --force to replace it\n", out_path.c_str());
    return 1;
  }
  std::string error;
  if (!spec.IsValid(&error)) {
    std::fprintf(stderr, "invalid build spec: %s\n", error.c_str());
    return 2;
  }

  const std::string tmp = out_path + ".building";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(tmp + suffix);
  bdx::GeneratorOptions options = bdx::DefaultGeneratorOptions();
  options.threads = threads;
  const auto start = std::chrono::steady_clock::now();
  options.progress = [&](int64_t done, int64_t total) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r%lld/%lld rows, %.0f s", static_cast<long long>(done),
                 static_cast<long long>(total), s);
  };
  bdx::GenerateResult result;
  {
    std::unique_ptr<bdx::Database> db;
    bdx::Status s = bdx::Database::Open(tmp, bdx::DatabaseOptions(), &db);
    if (s.ok()) s = bdx::GenerateBuild(db.get(), spec, options, &result);
    std::fprintf(stderr, "\n");
    if (!s.ok()) {
      std::fprintf(stderr, "build failed: %s\n", s.ToString().c_str());
      return 1;
    }
  }  // closing the last connection checkpoints the WAL into the main file
  // Ship one self-contained file in rollback-journal mode, compacted: it can be read from a
  // read-only location, and Database::Open switches a working copy to WAL.
  {
    sqlite3* raw = nullptr;
    int rc = sqlite3_open_v2(tmp.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr);
    if (rc == SQLITE_OK) {
      rc = sqlite3_exec(raw, "PRAGMA journal_mode = DELETE; VACUUM;", nullptr, nullptr, nullptr);
    }
    if (rc != SQLITE_OK) {
      std::fprintf(stderr, "cannot finalise %s: %s\n", tmp.c_str(),
                   raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc));
      sqlite3_close(raw);
      return 1;
    }
    sqlite3_close(raw);
  }
  std::error_code ec;
  fs::rename(tmp, out_path, ec);
  if (ec) {
    std::fprintf(stderr, "cannot rename %s to %s: %s\n", tmp.c_str(), out_path.c_str(),
                 ec.message().c_str());
    return 1;
  }
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(out_path + suffix, ec);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: build %s, %lld rows, %.1f s on %d threads\n", out_path.c_str(),
              result.version.c_str(), static_cast<long long>(result.rows_total), secs, threads);
  return 0;
}
