#include "offline/build_commands.h"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <thread>

#include "cli/bearing_flags.h"
#include "cli/build_spec_flags.h"
#include "cli/command_line.h"
#include "engine/build/build_generator.h"
#include "engine/build/calibrated_spec.h"
#include "engine/build/merge_shards.h"
#include "engine/core/bearing.h"
#include "engine/store/database_file.h"

namespace bdx {
namespace {

constexpr const char* kProgram = "bdxtool";

const CommandSpec& BuildShardSpec() {
  static const CommandSpec spec = {
      "build-shard",
      "--out FILE --bearing B --widths START:STOP:STEP --rpm R1,R2,... [--shard-index I]\n"
      "       [--shard-count N] [--balls N --ball-diameter-mm D --pitch-diameter-mm P ...]\n"
      "       [flags]",
      "Simulates, enhances and indexes the grid points of a damage database into FILE, without\n"
      "a server. With --shard-count N > 1 it computes only shard I (the points whose grid index\n"
      "is I mod N) into a shard file; `bdxtool merge-shards` joins the N shard files into one\n"
      "database, equal row for row to a single build. With N = 1 FILE is a whole database\n"
      "(e.g. deploy/default.db). FILE appears only when complete; work in progress is kept in\n"
      "FILE.building, and a rerun after a crash or SIGTERM resumes from its committed rows.\n"
      "--bearing names a built-in bearing, or with the geometry flags (those of `diagctl\n"
      "bearing add`) a user bearing, which is stored in FILE's bearings table and carried\n"
      "into the merged database.",
      ConcatFlags(ConcatFlags(BuildSpecFlags(), BearingGeometryFlags()),
                  {{"out", "FILE", "database file to write (required)"},
                   {"shard-index", "I", "this shard, 0..N-1 [$JOB_COMPLETION_INDEX, else 0]"},
                   {"shard-count", "N", "number of shards [1: a whole database]"},
                   {"threads", "N", "worker threads [the cores]"},
                   {"force", "", "replace FILE when it exists"},
                   {"quiet", "", "no progress lines on stderr"}})};
  return spec;
}

const CommandSpec& MergeShardsSpec() {
  static const CommandSpec spec = {
      "merge-shards",
      "--out FILE SHARD.db...",
      "Joins the shard files written by `bdxtool build-shard --shard-count N` into one database\n"
      "whose build is active. Refuses shards of different specs, a missing or repeated shard\n"
      "index, and an unfinished shard, before writing anything.",
      {{"out", "FILE", "database file to write (required)"},
       {"force", "", "replace FILE when it exists"}}};
  return spec;
}

// Sets *flag when SIGTERM or SIGINT arrives (they are blocked in every thread; this one
// takes them with sigwait). The thread is detached: the process exits after the command.
void InterruptOnSignals(std::atomic<bool>* flag) {
  std::thread([flag] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    int sig = 0;
    if (sigwait(&set, &sig) == 0) flag->store(true);
  }).detach();
}

// The build of `version` in db, or 0.
int64_t FindBuild(Database* db, const std::string& version, BuildInfo* info) {
  return db->GetBuildByVersion(version, info).ok() ? info->id : 0;
}

int BuildShard(const std::vector<std::string>& args, const char* env_index, std::ostream& out,
               std::ostream& err) {
  const CommandSpec& spec_flags = BuildShardSpec();
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, spec_flags, out, err, &a, &code, kProgram)) {
    return code;
  }
  auto usage_error = [&](const std::string& m) {
    err << "bdxtool build-shard: " << m << "\n";
    return 2;
  };
  if (!a.positionals().empty()) return usage_error("unexpected argument " + a.positionals()[0]);
  if (!a.Has("out")) return usage_error("--out FILE is required");
  GeneratorOptions gen = DefaultGeneratorOptions();
  if (Status s = a.GetInt("shard-count", 1, 1, 10000, &gen.shard_count); !s.ok()) {
    return usage_error(s.message());
  }
  int index_default = 0;
  if (!a.Has("shard-index") && env_index != nullptr && *env_index != '\0') {
    char* end = nullptr;
    const long v = std::strtol(env_index, &end, 10);
    if (*end != '\0' || v < 0) {
      return usage_error(std::string("JOB_COMPLETION_INDEX '") + env_index +
                         "' is not a shard index");
    }
    index_default = static_cast<int>(v);
  }
  if (Status s = a.GetInt("shard-index", index_default, 0, gen.shard_count - 1, &gen.shard_index);
      !s.ok()) {
    return usage_error(s.message() + " (shard-count " + std::to_string(gen.shard_count) + ")");
  }
  if (index_default >= gen.shard_count && !a.Has("shard-index")) {
    return usage_error("JOB_COMPLETION_INDEX " + std::to_string(index_default) +
                       " is not below --shard-count " + std::to_string(gen.shard_count));
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (Status s = a.GetInt("threads", cores, 1, 256, &gen.threads); !s.ok()) {
    return usage_error(s.message());
  }
  BuildSpec spec;
  if (Status s = BuildSpecFromArgs(a, &spec); !s.ok()) return usage_error(s.message());
  BearingGeometry geometry;  // the catalog's spelling, so that every shard names it alike
  BearingRecord user;        // a bearing given by its geometry flags
  const bool user_bearing = HasBearingGeometryFlags(a);
  if (user_bearing) {
    if (FindBearing(spec.bearing, &geometry).ok()) {
      return usage_error("--bearing " + geometry.designation +
                         " is built in; name a user bearing's geometry another way");
    }
    BearingFlagValues v;
    if (Status s = BearingFlagValuesFromArgs(a, &v); !s.ok()) return usage_error(s.message());
    if (Status s = BearingGeometryFromFlagValues(v, spec.bearing, &geometry,
                                                 &user.ring_dimensions_estimated);
        !s.ok()) {
      return usage_error(s.message());
    }
    user.geometry = geometry;
  } else if (Status s = FindBearing(spec.bearing, &geometry); !s.ok()) {
    return usage_error(s.message() +
                       "; a user bearing needs its geometry: --balls N --ball-diameter-mm D "
                       "--pitch-diameter-mm P");
  }
  spec.bearing = geometry.designation;
  if (Status s = ApplyCalibrationBackground(&spec); !s.ok()) return usage_error(s.message());
  if (Status s = GeneratorOptionsForSpec(spec, gen, &gen); !s.ok()) {
    return usage_error(s.message());
  }
  if (Status s = ApplyDefaultBackground(&spec, geometry, gen.simulate, nullptr); !s.ok()) {
    err << "bdxtool build-shard: " << s.ToString() << "\n";
    return 1;
  }
  std::atomic<bool> interrupt{false};
  InterruptOnSignals(&interrupt);
  gen.interrupt = &interrupt;
  const auto start = std::chrono::steady_clock::now();
  int64_t first_done = -1;
  const bool quiet = a.Has("quiet");
  gen.progress = [&](int64_t done, int64_t total) {
    if (quiet) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (first_done < 0) first_done = done;
    const double rate = s > 0 ? static_cast<double>(done - first_done) / s : 0;
    char line[160];
    std::snprintf(line, sizeof(line), "shard %d/%d: %lld/%lld rows, %.1f rows/s, ETA %.0f s\n",
                  gen.shard_index, gen.shard_count, static_cast<long long>(done),
                  static_cast<long long>(total), rate,
                  rate > 0 ? static_cast<double>(total - done) / rate : 0.0);
    err << line << std::flush;
  };

  const std::string path = a.Get("out");
  // The version this run's build has in the file, so that a rerun finds it and resumes.
  const std::string version = PlannedBuildVersion(spec, gen);
  GenerateResult result;
  Status s = WriteDatabaseFile(path, a.Has("force"), PartialFile::kResume, [&](Database* db) {
    if (user_bearing) BDX_RETURN_IF_ERROR(db->EnsureBearing(user));  // a rerun finds it
    BuildInfo info;
    const int64_t id = version.empty() ? 0 : FindBuild(db, version, &info);
    if (id != 0 && info.state == BuildState::kComplete) return Status::Ok();
    if (id != 0 && info.state == BuildState::kBuilding) {
      err << "resuming " << version << " in " << db->path() << "\n";
      return RunBuild(db, id, spec, gen, &result);
    }
    if (id != 0) {
      return Status::FailedPrecondition(path + ".building holds build " + version + " in state " +
                                        std::string(BuildStateToString(info.state)) +
                                        "; remove it to start again");
    }
    return GenerateBuild(db, spec, gen, &result);
  });
  if (!s.ok()) {
    err << "bdxtool build-shard: " << s.message() << "\n";
    if (s.code() == Status::Code::kCancelled) {
      err << "committed rows are kept in " << path << ".building; rerun the same command to "
          << "resume\n";
    }
    return 1;
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out << path << ": build " << (result.version.empty() ? version : result.version) << ", "
      << result.rows_total << " rows (" << result.rows_computed << " computed now) in "
      << std::fixed << std::setprecision(1) << secs << " s on " << gen.threads << " threads\n";
  return 0;
}

int MergeShardFiles(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const CommandSpec& spec = MergeShardsSpec();
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, spec, out, err, &a, &code, kProgram)) return code;
  if (!a.Has("out") || a.positionals().empty()) {
    err << "bdxtool merge-shards: --out FILE and at least one shard file are required\n";
    return 2;
  }
  MergeSummary summary;
  Status s =
      WriteDatabaseFile(a.Get("out"), a.Has("force"), PartialFile::kDiscard,
                        [&](Database* db) { return MergeShards(a.positionals(), db, &summary); });
  if (!s.ok()) {
    err << "bdxtool merge-shards: " << s.message() << "\n";
    return 1;
  }
  out << a.Get("out") << ": build " << summary.version << ", " << summary.rows << " rows from "
      << summary.shard_count << " shards\n";
  return 0;
}

}  // namespace

bool IsBuildCommand(const std::string& argv1) {
  return argv1 == "build-shard" || argv1 == "merge-shards";
}

int RunBuildCommand(const std::vector<std::string>& args, const char* env_shard_index,
                    std::ostream& out, std::ostream& err) {
  if (args.empty() || !IsBuildCommand(args[0])) {
    err << "bdxtool: expected build-shard or merge-shards\n";
    return 2;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  return args[0] == "build-shard" ? BuildShard(rest, env_shard_index, out, err)
                                  : MergeShardFiles(rest, out, err);
}

}  // namespace bdx
