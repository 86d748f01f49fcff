// Argument parsing for diagctl's commands: "--flag value", "--flag=value", boolean flags,
// positionals; every command gets --help from its spec.
#ifndef BEARINGDX_CLI_COMMAND_LINE_H_
#define BEARINGDX_CLI_COMMAND_LINE_H_

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// diagctl's exit codes, for scripts.
enum ExitCode : int {
  kExitOk = 0,           // the command did what was asked
  kExitFailure = 1,      // it ran but something failed (a window, a file, a server error)
  kExitUsage = 2,        // bad command line
  kExitUnreachable = 3,  // the server could not be reached
};

struct FlagSpec {
  std::string name;        // without dashes
  std::string value_name;  // e.g. "HZ"; empty for a boolean flag
  std::string help;
  bool repeatable = false;
};

struct CommandSpec {
  std::string name;      // e.g. "diagnose"
  std::string synopsis;  // e.g. "FILE... [--rpm R]"
  std::string description;
  std::vector<FlagSpec> flags;
};

class ParsedArgs {
 public:
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  // Last value given (or `fallback`).
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> GetAll(const std::string& name) const;
  // InvalidArgument naming the flag when the value is not a number / is out of [lo, hi].
  Status GetDouble(const std::string& name, double fallback, double lo, double hi,
                   double* out) const;
  Status GetInt(const std::string& name, int fallback, int lo, int hi, int* out) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help() const { return help_; }

 private:
  friend Status ParseCommandArgs(const std::vector<std::string>&, const CommandSpec&, ParsedArgs*);
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

// Splits a flag word "--name=value" into name and value (returns true: a value was attached)
// or "--name" into name (returns false, value cleared). `word` starts with "--". Shared by
// diagctl's and diagd's parsers.
bool SplitFlagWord(const std::string& word, std::string* name, std::string* value);

// A flag's comma-separated value "A,B,...": InvalidArgument naming --`flag` when it is empty
// or has an empty item.
Status SplitFlagList(const std::string& text, const std::string& flag,
                     std::vector<std::string>* out);
// A finite number, or InvalidArgument "--flag: 'text' is not a number".
Status ParseFlagNumber(const std::string& text, const std::string& flag, double* out);
// SplitFlagList then ParseFlagNumber on each item, appended to *out.
Status ParseFlagNumberList(const std::string& text, const std::string& flag,
                           std::vector<double>* out);

// Parses `args` (the words after the command name) against `spec`. "--help"/"-h" sets help().
Status ParseCommandArgs(const std::vector<std::string>& args, const CommandSpec& spec,
                        ParsedArgs* out);

// The program part of diagctl's usage lines (its global flags).
inline constexpr char kDiagctlProgram[] = "diagctl [--server HOST:PORT] [--timeout-s S]";

// ParseCommandArgs plus the --help and bad-usage handling every command shares. True: run
// the command. False: return *exit_code, which is kExitOk after the usage went to `out`
// (--help) or kExitUsage after "PROGRAM NAME: message (see PROGRAM NAME --help)" went to
// `err` (PROGRAM: the first word of `program`, e.g. diagctl or diagd).
bool ParseCommandArgsOrExit(const std::vector<std::string>& args, const CommandSpec& spec,
                            std::ostream& out, std::ostream& err, ParsedArgs* parsed,
                            int* exit_code, const std::string& program = kDiagctlProgram);

// "usage: PROGRAM NAME SYNOPSIS\n\nDESCRIPTION\n\nflags:\n  --x V  help\n".
std::string CommandUsage(const CommandSpec& spec, const std::string& program = kDiagctlProgram);

}  // namespace bdx

#endif  // BEARINGDX_CLI_COMMAND_LINE_H_
