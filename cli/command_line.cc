#include "cli/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bdx {
namespace {

const FlagSpec* FindFlag(const CommandSpec& spec, const std::string& name) {
  for (const FlagSpec& f : spec.flags) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string ParsedArgs::Get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> ParsedArgs::GetAll(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

Status ParsedArgs::GetDouble(const std::string& name, double fallback, double lo, double hi,
                             double* out) const {
  if (!Has(name)) {
    *out = fallback;
    return Status::Ok();
  }
  const std::string v = Get(name);
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0 || !std::isfinite(d)) {
    return Status::InvalidArgument("--" + name + ": expected a number, got '" + v + "'");
  }
  if (d < lo || d > hi) {
    return Status::InvalidArgument("--" + name + " must be in [" + Num(lo) + ", " + Num(hi) +
                                   "], got " + v);
  }
  *out = d;
  return Status::Ok();
}

Status ParsedArgs::GetInt(const std::string& name, int fallback, int lo, int hi, int* out) const {
  double d = 0;
  BDX_RETURN_IF_ERROR(GetDouble(name, fallback, lo, hi, &d));
  if (d != std::floor(d)) {
    return Status::InvalidArgument("--" + name + ": expected an integer, got '" + Get(name) + "'");
  }
  *out = static_cast<int>(d);
  return Status::Ok();
}

bool SplitFlagWord(const std::string& word, std::string* name, std::string* value) {
  const size_t eq = word.find('=', 2);
  *name = word.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
  *value = eq == std::string::npos ? std::string() : word.substr(eq + 1);
  return eq != std::string::npos;
}

Status ParseCommandArgs(const std::vector<std::string>& args, const CommandSpec& spec,
                        ParsedArgs* out) {
  *out = ParsedArgs();
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out->help_ = true;
      continue;
    }
    if (a.size() < 3 || a.rfind("--", 0) != 0) {
      out->positionals_.push_back(a);
      continue;
    }
    std::string name, value;
    const bool has_value = SplitFlagWord(a, &name, &value);
    const FlagSpec* f = FindFlag(spec, name);
    if (!f) {
      return Status::InvalidArgument("unknown flag --" + name);
    }
    if (f->value_name.empty()) {
      if (has_value) {
        return Status::InvalidArgument("--" + name + " takes no value");
      }
      value = "true";
    } else if (!has_value) {
      if (i + 1 >= args.size()) return Status::InvalidArgument("--" + name + ": missing value");
      value = args[++i];
    }
    auto& list = out->values_[name];
    // A single-valued flag given again takes the later value, so flags appended to a
    // recipe file's ($(cat deploy/default-db.args) --version NEW) override it.
    if (!f->repeatable) list.clear();
    list.push_back(value);
  }
  return Status::Ok();
}

bool ParseCommandArgsOrExit(const std::vector<std::string>& args, const CommandSpec& spec,
                            std::ostream& out, std::ostream& err, ParsedArgs* parsed,
                            int* exit_code, const std::string& program) {
  if (Status s = ParseCommandArgs(args, spec, parsed); !s.ok()) {
    const std::string command = program.substr(0, program.find(' ')) + " " + spec.name;
    err << command << ": " << s.message() << " (see " << command << " --help)\n";
    *exit_code = kExitUsage;
    return false;
  }
  if (parsed->help()) {
    out << CommandUsage(spec, program);
    *exit_code = kExitOk;
    return false;
  }
  return true;
}

std::string CommandUsage(const CommandSpec& spec, const std::string& program) {
  std::ostringstream os;
  os << "usage: " << program << " " << spec.name
     << (spec.synopsis.empty() ? "" : " " + spec.synopsis) << "\n\n"
     << spec.description << "\n";
  if (!spec.flags.empty()) {
    os << "\nflags:\n";
    for (const FlagSpec& f : spec.flags) {
      std::string lhs = "  --" + f.name + (f.value_name.empty() ? "" : " " + f.value_name);
      if (lhs.size() < 26) lhs.resize(26, ' ');
      os << lhs << " " << f.help << (f.repeatable ? " (repeatable)" : "") << "\n";
    }
  }
  os << "  --help                   this text\n";
  return os.str();
}

Status SplitFlagList(const std::string& text, const std::string& flag,
                     std::vector<std::string>* out) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) {
      std::string message = "--" + flag;
      message += " '" + text + "': empty item";
      return Status::InvalidArgument(message);
    }
    out->push_back(item);
  }
  if (out->empty()) return Status::InvalidArgument("--" + flag + " is empty");
  return Status::Ok();
}

Status ParseFlagNumber(const std::string& text, const std::string& flag, double* out) {
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(*out)) {
    return Status::InvalidArgument("--" + flag + ": '" + text + "' is not a number");
  }
  return Status::Ok();
}

Status ParseFlagNumberList(const std::string& text, const std::string& flag,
                           std::vector<double>* out) {
  std::vector<std::string> items;
  BDX_RETURN_IF_ERROR(SplitFlagList(text, flag, &items));
  for (const std::string& item : items) {
    double v = 0;
    BDX_RETURN_IF_ERROR(ParseFlagNumber(item, flag, &v));
    out->push_back(v);
  }
  return Status::Ok();
}

}  // namespace bdx
