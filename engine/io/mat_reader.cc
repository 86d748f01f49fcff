// CWRU MATLAB .mat reader (matio). The file's structure is checked by us before matio sees it,
// so that truncated or garbage files become Corruption instead of a read past the end.
#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/file_util.h"
#include "engine/io/mat_structure.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

// matio reports problems through a global log function; by default it prints to stderr. We keep
// the last message per thread to put into our Status instead.
thread_local std::string t_matio_last_message;

void MatioLog(int /*log_level*/, char* message) { t_matio_last_message = message ? message : ""; }

void InstallMatioLogger() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("bearingdx", &MatioLog); });
}

std::string MatioDetail() {
  if (t_matio_last_message.empty()) return "";
  return " (matio: " + t_matio_last_message + ")";
}

// matio (with HDF5 for v7.3 files) is not known to be thread-safe: one file at a time.
std::mutex g_matio_mutex;

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

// Parses "X<digits><rest>" and returns the digits; false otherwise.
bool ParseCwruName(std::string_view name, std::string_view rest, std::string* number) {
  if (name.size() < 2 + rest.size() || name[0] != 'X') return false;
  if (name.substr(name.size() - rest.size()) != rest) return false;
  const std::string_view digits = name.substr(1, name.size() - 1 - rest.size());
  if (digits.empty()) return false;
  for (char c : digits) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  *number = std::string(digits);
  return true;
}

size_t ElementCount(const matvar_t& v) {
  size_t n = 1;
  for (int i = 0; i < v.rank; ++i) n *= v.dims[i];
  return v.rank > 0 ? n : 0;
}

std::string DimsString(const matvar_t& v) {
  std::string s;
  for (int i = 0; i < v.rank; ++i) {
    if (i > 0) s += 'x';
    s += std::to_string(v.dims[i]);
  }
  return s;
}

bool IsNumericClass(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

size_t ClassBytes(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return 8;
    case MAT_C_SINGLE:
    case MAT_C_INT32:
    case MAT_C_UINT32:
      return 4;
    case MAT_C_INT16:
    case MAT_C_UINT16:
      return 2;
    case MAT_C_INT8:
    case MAT_C_UINT8:
      return 1;
    default:
      return 0;
  }
}

template <typename T>
void Convert(const void* data, size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  out->resize(n);
  for (size_t i = 0; i < n; ++i) (*out)[i] = static_cast<double>(p[i]);
}

// Checks that `info` is a real, non-empty numeric vector; `what` names it in messages.
Status CheckNumericVector(const std::string& path, const matvar_t& info, size_t max_samples) {
  const std::string what = "'" + path + "': variable " + std::string(info.name ? info.name : "?");
  if (!IsNumericClass(info.class_type) || info.isLogical) {
    return Status::Corruption(what + " is not a numeric array (MATLAB class " +
                              std::to_string(static_cast<int>(info.class_type)) + ")");
  }
  if (info.isComplex) return Status::Corruption(what + " is complex; a real signal is required");
  if (info.rank < 1 || info.dims == nullptr) return Status::Corruption(what + " has no shape");
  const size_t n = ElementCount(info);
  if (n == 0) return Status::Corruption(what + " is empty (" + DimsString(info) + ")");
  size_t non_singleton = 0;
  for (int i = 0; i < info.rank; ++i) non_singleton += info.dims[i] > 1;
  if (non_singleton > 1) {
    return Status::Corruption(what + " is a " + DimsString(info) +
                              " matrix; a vector (one channel) is required");
  }
  if (n > max_samples) {
    return Status::InvalidArgument(
        what + " has " + std::to_string(n) +
        " samples, more than ReadOptions::max_samples = " + std::to_string(max_samples));
  }
  return Status::Ok();
}

// The field `dotted` ("bearing.gs", "a.b.c") of a 1x1 struct `top`, or `top` itself for a
// plain name; null when a part is missing or a struct on the way is not 1x1.
const matvar_t* FieldOf(const matvar_t* top, const std::string& dotted) {
  const matvar_t* v = top;
  size_t start = dotted.find('.');
  while (v != nullptr && start != std::string::npos) {
    const size_t end = dotted.find('.', start + 1);
    const std::string part =
        dotted.substr(start + 1, end == std::string::npos ? end : end - start - 1);
    if (v->class_type != MAT_C_STRUCT || ElementCount(*v) != 1) return nullptr;
    v = Mat_VarGetStructFieldByName(const_cast<matvar_t*>(v), part.c_str(), 0);
    start = end;
  }
  return v;
}

// Reads variable `name` (a struct field as "bearing.gs") as doubles. Its header is checked
// first (CheckNumericVector): matio allocates what the header declares when it reads the
// data, e.g. gigabytes for a sparse array whose dimensions its few bytes do not back.
Status ReadVector(const std::string& path, mat_t* mat, const std::string& name, size_t max_samples,
                  std::vector<double>* values) {
  t_matio_last_message.clear();
  const std::string top = name.substr(0, name.find('.'));
  {
    VarPtr info(Mat_VarReadInfo(mat, top.c_str()));
    const matvar_t* field = info ? FieldOf(info.get(), name) : nullptr;
    if (!field) {
      return Status::Corruption("'" + path + "': cannot read the header of variable " + name +
                                MatioDetail());
    }
    BDX_RETURN_IF_ERROR(CheckNumericVector(path, *field, max_samples));
  }
  VarPtr whole(Mat_VarRead(mat, top.c_str()));
  const matvar_t* var = whole ? FieldOf(whole.get(), name) : nullptr;
  if (!var) {
    return Status::Corruption("'" + path + "': cannot read the data of variable " + name +
                              MatioDetail());
  }
  BDX_RETURN_IF_ERROR(CheckNumericVector(path, *var, max_samples));
  const size_t n = ElementCount(*var);
  if (var->data == nullptr || var->nbytes < n * ClassBytes(var->class_type)) {
    return Status::Corruption("'" + path + "': variable " + name + " declares " +
                              std::to_string(n) + " elements but holds fewer bytes" +
                              MatioDetail());
  }
  switch (var->class_type) {
    case MAT_C_DOUBLE:
      Convert<double>(var->data, n, values);
      break;
    case MAT_C_SINGLE:
      Convert<float>(var->data, n, values);
      break;
    case MAT_C_INT8:
      Convert<int8_t>(var->data, n, values);
      break;
    case MAT_C_UINT8:
      Convert<uint8_t>(var->data, n, values);
      break;
    case MAT_C_INT16:
      Convert<int16_t>(var->data, n, values);
      break;
    case MAT_C_UINT16:
      Convert<uint16_t>(var->data, n, values);
      break;
    case MAT_C_INT32:
      Convert<int32_t>(var->data, n, values);
      break;
    case MAT_C_UINT32:
      Convert<uint32_t>(var->data, n, values);
      break;
    case MAT_C_INT64:
      Convert<int64_t>(var->data, n, values);
      break;
    case MAT_C_UINT64:
      Convert<uint64_t>(var->data, n, values);
      break;
    default:
      return Status::Internal("unhandled numeric class");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite((*values)[i])) {
      return Status::Corruption("'" + path + "': variable " + name + "[" + std::to_string(i) +
                                "] is " + (std::isnan((*values)[i]) ? "NaN" : "infinite"));
    }
  }
  return Status::Ok();
}

struct VarInfo {
  std::string name;
  std::string number;  // the <nnn> of CWRU names, "" otherwise
};

// "a, b, c" of the variables present, for messages.
std::string NameList(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A variable the user named must exist (a field of a 1x1 struct as "bearing.gs").
Status CheckNamed(const std::string& path, const std::string& flag, const std::string& name,
                  const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (n == name) return Status::Ok();
  }
  return Status::NotFound("'" + path + "' has no variable " + name + " (--" + flag +
                          "); variables present: " + NameList(names));
}

// The one value of a scalar variable `name`, which must be finite and > 0 (a rate) or >= 0.
Status ReadScalar(const std::string& path, mat_t* mat, const std::string& name, bool positive,
                  double* value);

Status ReadScalar(const std::string& path, mat_t* mat, const std::string& name, bool positive,
                  double* value) {
  std::vector<double> v;
  BDX_RETURN_IF_ERROR(ReadVector(path, mat, name, 1, &v));
  if (v.size() != 1 || !std::isfinite(v[0]) || v[0] < 0 || (positive && v[0] == 0)) {
    return Status::InvalidArgument("'" + path + "': variable " + name + " must hold one " +
                                   (positive ? "positive" : "non-negative") + " number");
  }
  *value = v[0];
  return Status::Ok();
}

}  // namespace

Status ReadMatFile(const std::string& path, const ReadOptions& options, Recording* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  uint64_t size = 0;
  BDX_RETURN_IF_ERROR(CheckRegularFile(path, &size));
  bool is_v73 = false;
  BDX_RETURN_IF_ERROR(internal::CheckMatStructure(path, size, options.max_samples, &is_v73));

  InstallMatioLogger();
  std::lock_guard<std::mutex> lock(g_matio_mutex);
  t_matio_last_message.clear();
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    return Status::Corruption("'" + path + "': matio cannot open it as a MAT file" +
                              (is_v73 ? " (v7.3/HDF5 files need matio built with HDF5)" : "") +
                              MatioDetail());
  }

  // One pass over the variable headers (no data): the channel, the rpm and every numeric vector.
  std::string channel = options.channel;
  for (char& c : channel) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const std::string suffix = "_" + channel + "_time";
  std::vector<std::string> all_names;
  std::vector<VarInfo> candidates;
  std::vector<VarInfo> rpm_vars;
  std::vector<std::string> vectors;  // numeric, real, more than one element
  for (;;) {
    VarPtr info(Mat_VarReadNextInfo(mat.get()));
    if (!info) break;
    const std::string name = info->name ? info->name : "";
    // A 1x1 struct's fields (nested ones too) are variables named "struct.field".
    std::vector<std::pair<std::string, const matvar_t*>> entries = {{name, info.get()}};
    for (size_t e = 0; e < entries.size(); ++e) {
      const auto [entry_name, v] = entries[e];
      if (v->class_type == MAT_C_STRUCT && ElementCount(*v) == 1) {
        const unsigned fields = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v));
        char* const* field_names = Mat_VarGetStructFieldnames(v);
        for (unsigned k = 0; k < fields && field_names != nullptr && entries.size() < 256; ++k) {
          const matvar_t* f = Mat_VarGetStructFieldByIndex(const_cast<matvar_t*>(v), k, 0);
          if (f != nullptr && field_names[k] != nullptr) {
            entries.push_back({entry_name + "." + field_names[k], f});
          }
        }
        continue;
      }
      all_names.push_back(entry_name);
      if (CheckNumericVector(path, *v, options.max_samples).ok() && ElementCount(*v) > 1) {
        vectors.push_back(entry_name);
      }
    }
    std::string number;
    if (ParseCwruName(name, suffix, &number)) {
      candidates.push_back({name, number});
    } else if (ParseCwruName(name, "RPM", &number)) {
      rpm_vars.push_back({name, number});
    }
  }
  if (all_names.empty()) {
    return Status::Corruption("'" + path + "': no readable variables" + MatioDetail());
  }
  if (!options.variable.empty()) {
    BDX_RETURN_IF_ERROR(CheckNamed(path, "variable", options.variable, all_names));
    candidates = {{options.variable, ""}};
  } else if (candidates.empty() && vectors.size() == 1) {
    candidates = {{vectors.front(), ""}};  // not CWRU's naming, but only one signal
  }
  if (candidates.empty()) {
    return Status::NotFound("'" + path + "' has no variable X<nnn>" + suffix + " (channel " +
                            options.channel + ") and " + std::to_string(vectors.size()) +
                            " numeric vectors; select the signal with --variable NAME " +
                            "(variables present: " + NameList(all_names) + ")");
  }
  // Files with several recordings of the channel: the one whose number matches the rpm.
  const VarInfo* chosen = &candidates.front();
  const VarInfo* rpm = rpm_vars.empty() ? nullptr : &rpm_vars.front();
  bool matched = false;
  for (const VarInfo& r : rpm_vars) {
    for (const VarInfo& c : candidates) {
      if (!matched && c.number == r.number) {
        chosen = &c;
        rpm = &r;
        matched = true;
      }
    }
  }
  Recording rec;
  BDX_RETURN_IF_ERROR(
      ReadVector(path, mat.get(), chosen->name, options.max_samples, &rec.samples_g));
  rec.variable = chosen->name;
  if (rpm != nullptr) {
    std::vector<double> rpm_values;
    BDX_RETURN_IF_ERROR(ReadVector(path, mat.get(), rpm->name, 1'000'000, &rpm_values));
    if (rpm_values[0] < 0) {
      return Status::Corruption("'" + path + "': " + rpm->name + " = " +
                                std::to_string(rpm_values[0]) + " rpm is negative");
    }
    rec.shaft_speed_rpm = rpm_values[0];
  }
  if (!options.rpm_variable.empty()) {
    BDX_RETURN_IF_ERROR(CheckNamed(path, "rpm-variable", options.rpm_variable, all_names));
    BDX_RETURN_IF_ERROR(
        ReadScalar(path, mat.get(), options.rpm_variable, false, &rec.shaft_speed_rpm));
  }
  rec.sample_rate_hz = options.sample_rate_hz;  // CWRU files carry no rate
  if (!options.fs_variable.empty()) {
    BDX_RETURN_IF_ERROR(CheckNamed(path, "fs-variable", options.fs_variable, all_names));
    BDX_RETURN_IF_ERROR(
        ReadScalar(path, mat.get(), options.fs_variable, true, &rec.sample_rate_hz));
  }
  *out = std::move(rec);
  return Status::Ok();
}

}  // namespace bdx
