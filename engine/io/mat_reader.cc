// CWRU MATLAB .mat reader (matio). The file's structure is checked by us before matio sees it,
// so that truncated or garbage files become Corruption instead of a read past the end.
#include <matio.h>
#include <zlib.h>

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
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

constexpr size_t kMatHeaderBytes = 128;
constexpr uint32_t kMiMatrix = 14;
constexpr uint32_t kMiCompressed = 15;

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

uint32_t ReadU32(const unsigned char* p, bool little_endian) {
  if (little_endian) return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t{p[3]} << 24);
  return (uint32_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
}

// --- Structure checks ----------------------------------------------------------------------
// matio trusts the sizes inside a file: a damaged dimension makes it return garbage memory as
// samples. So before matio reads anything we check that every top-level element lies inside the
// file, that compressed ones inflate completely, and that each numeric array's data element
// holds exactly rows x cols values.

constexpr size_t kPrefixBytes = 4096;  // enough for the flags, dims and name sub-elements
// Longest array name accepted, bytes (MATLAB's own limit is 63 characters).
constexpr uint64_t kMaxNameBytes = 1024;

// MATLAB array classes (mxCLASS) that hold numbers.
bool IsNumericMxClass(uint32_t mx_class) { return mx_class >= 6 && mx_class <= 15; }

// Bytes per value of a MAT data type (miINT8 = 1 ... miUINT64 = 13); 0 if not numeric.
size_t MiTypeBytes(uint32_t type) {
  switch (type) {
    case 1:
    case 2:
      return 1;  // miINT8, miUINT8
    case 3:
    case 4:
      return 2;  // miINT16, miUINT16
    case 5:
    case 6:
    case 7:
      return 4;  // miINT32, miUINT32, miSINGLE
    case 9:
    case 12:
    case 13:
      return 8;  // miDOUBLE, miINT64, miUINT64
    default:
      return 0;
  }
}

struct SubTag {
  uint32_t type = 0;
  uint64_t bytes = 0;
  uint64_t data = 0;  // offset of the data within the matrix payload
  uint64_t next = 0;  // offset of the following sub-element
};

// Reads the sub-element tag at `pos` of a matrix payload of which `prefix` holds the first
// bytes. Handles the 8-byte "small data element" form.
bool ReadSubTag(const std::vector<unsigned char>& prefix, uint64_t pos, bool le, SubTag* t) {
  if (pos + 8 > prefix.size()) return false;
  const uint32_t w0 = ReadU32(&prefix[pos], le);
  if (w0 >> 16) {
    t->type = w0 & 0xFFFF;
    t->bytes = w0 >> 16;
    t->data = pos + 4;
    t->next = pos + 8;
    return t->bytes <= 4;
  }
  t->type = w0;
  t->bytes = ReadU32(&prefix[pos + 4], le);
  t->data = pos + 8;
  t->next = pos + 8 + ((t->bytes + 7) / 8) * 8;
  return true;
}

// Checks one miMATRIX payload (`payload_bytes` long; `prefix` = its first bytes). Only numeric
// arrays are checked in depth: they are the ones whose data we read.
Status CheckMatrixPayload(const std::vector<unsigned char>& prefix, uint64_t payload_bytes, bool le,
                          const std::string& where) {
  auto bad = [&](const std::string& why) { return Status::Corruption(where + ": " + why); };
  SubTag flags, dims, name, real;
  if (!ReadSubTag(prefix, 0, le, &flags) || flags.type != 6 || flags.bytes != 8 ||
      flags.data + 8 > prefix.size()) {
    return bad("array flags sub-element is missing or malformed");
  }
  const uint32_t mx_class = ReadU32(&prefix[flags.data], le) & 0xFF;
  if (!ReadSubTag(prefix, flags.next, le, &dims) || dims.type != 5 || dims.bytes < 8 ||
      dims.bytes % 4 != 0 || dims.data + dims.bytes > prefix.size()) {
    return bad("dimensions sub-element is missing or malformed");
  }
  uint64_t count = 1;
  for (uint64_t i = 0; i < dims.bytes / 4; ++i) {
    const int32_t d = static_cast<int32_t>(ReadU32(&prefix[dims.data + 4 * i], le));
    if (d < 0) return bad("negative dimension " + std::to_string(d));
    if (d != 0 && count > (uint64_t{1} << 56) / static_cast<uint64_t>(d)) {
      return bad("dimensions overflow");
    }
    count *= static_cast<uint64_t>(d);
  }
  // The name comes next in every array class; matio allocates its declared length before it
  // reads it, so a name claiming gigabytes must be refused here.
  if (!ReadSubTag(prefix, dims.next, le, &name) || name.type != 1) {
    return bad("array name sub-element is missing or malformed");
  }
  if (name.bytes > kMaxNameBytes || name.data + name.bytes > payload_bytes) {
    return bad("array name claims " + std::to_string(name.bytes) + " bytes (at most " +
               std::to_string(kMaxNameBytes) + ", inside the variable's " +
               std::to_string(payload_bytes) + ")");
  }
  if (!IsNumericMxClass(mx_class)) {
    // matio allocates for the declared dimensions when it reads the header, so even arrays we
    // never read must not claim more elements than their bytes can hold (each takes at least
    // one byte; sparse arrays, class 5, store only their non-zeros and are exempt).
    if (mx_class != 5 && count > payload_bytes) {
      return bad("dimensions give " + std::to_string(count) + " elements but the variable holds " +
                 std::to_string(payload_bytes) + " bytes");
    }
    return Status::Ok();
  }
  if (!ReadSubTag(prefix, name.next, le, &real)) return bad("real-part sub-element is missing");
  const size_t value_bytes = MiTypeBytes(real.type);
  if (value_bytes == 0) {
    return bad("real part has data type " + std::to_string(real.type) + ", not a number type");
  }
  if (real.bytes != count * value_bytes) {
    return bad("dimensions give " + std::to_string(count) + " values (" +
               std::to_string(count * value_bytes) + " bytes) but the data element holds " +
               std::to_string(real.bytes) + " bytes");
  }
  if (real.data + real.bytes > payload_bytes) {
    return bad("data runs past the end of its variable (" + std::to_string(real.data + real.bytes) +
               " > " + std::to_string(payload_bytes) + " bytes)");
  }
  return Status::Ok();
}

// Inflates a miCOMPRESSED element completely (streaming; keeps only the first bytes) and checks
// the miMATRIX inside it. `max_inflated` bounds the work on a hostile file.
Status CheckCompressedElement(std::ifstream& in, uint64_t offset, uint64_t bytes, bool le,
                              uint64_t max_inflated, const std::string& where) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return Status::Internal("zlib inflateInit failed");
  std::vector<unsigned char> input(1 << 16), output(1 << 16), prefix;
  uint64_t remaining = bytes, inflated = 0;
  in.seekg(static_cast<std::streamoff>(offset));
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (z.avail_in == 0) {
      if (remaining == 0) break;
      const size_t n = static_cast<size_t>(std::min<uint64_t>(remaining, input.size()));
      if (!in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(n))) {
        inflateEnd(&z);
        return Status::IoError(where + ": read failed");
      }
      remaining -= n;
      z.next_in = input.data();
      z.avail_in = static_cast<uInt>(n);
    }
    z.next_out = output.data();
    z.avail_out = static_cast<uInt>(output.size());
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      inflateEnd(&z);
      return Status::Corruption(where + ": compressed data is damaged (zlib: " +
                                (z.msg ? z.msg : std::to_string(rc)) + ")");
    }
    const size_t produced = output.size() - z.avail_out;
    const size_t keep =
        std::min(produced, kPrefixBytes + 8 - std::min(prefix.size(), kPrefixBytes + 8));
    prefix.insert(prefix.end(), output.begin(), output.begin() + keep);
    inflated += produced;
    if (inflated > max_inflated) {
      inflateEnd(&z);
      return Status::InvalidArgument(where + ": inflates to more than " +
                                     std::to_string(max_inflated) +
                                     " bytes, beyond ReadOptions::max_samples");
    }
    if (rc == Z_BUF_ERROR && z.avail_in == 0 && remaining == 0) break;
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) return Status::Corruption(where + ": compressed data is truncated");
  if (prefix.size() < 8) return Status::Corruption(where + ": compressed element is empty");
  const uint32_t type = ReadU32(prefix.data(), le);
  const uint64_t payload = ReadU32(prefix.data() + 4, le);
  if (type != kMiMatrix) {
    return Status::Corruption(where + ": compressed element holds type " + std::to_string(type) +
                              ", not miMATRIX");
  }
  if (payload > inflated - 8) {
    return Status::Corruption(where + ": compressed variable is truncated (" +
                              std::to_string(inflated - 8) + " of " + std::to_string(payload) +
                              " bytes)");
  }
  prefix.erase(prefix.begin(), prefix.begin() + 8);
  return CheckMatrixPayload(prefix, payload, le, where);
}

// Checks the 128-byte header and the top-level elements (see above). Sets *is_v73 for
// HDF5-based v7.3 files, whose structure matio (HDF5) checks itself.
Status CheckMatStructure(const std::string& path, uint64_t size, size_t max_samples, bool* is_v73) {
  *is_v73 = false;
  if (size == 0) return Status::Corruption("'" + path + "' is empty (0 bytes), not a MAT file");
  if (size < kMatHeaderBytes) {
    return Status::Corruption("'" + path + "' has " + std::to_string(size) +
                              " bytes, fewer than the 128-byte MAT-file header");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError("'" + path + "': cannot open for reading");
  unsigned char header[kMatHeaderBytes];
  if (!in.read(reinterpret_cast<char*>(header), kMatHeaderBytes)) {
    return Status::IoError("'" + path + "': cannot read the MAT-file header");
  }
  if (std::memcmp(header, "MATLAB", 6) != 0) {
    return Status::Corruption("'" + path +
                              "' is not a MATLAB v5/v7 MAT file (header does not start with "
                              "'MATLAB')");
  }
  bool le;
  if (header[126] == 'I' && header[127] == 'M') {
    le = true;
  } else if (header[126] == 'M' && header[127] == 'I') {
    le = false;
  } else {
    return Status::Corruption("'" + path + "': MAT header has no endian indicator 'IM'/'MI'");
  }
  const unsigned version =
      le ? (header[124] | (header[125] << 8)) : ((header[124] << 8) | header[125]);
  if (version == 0x0200) {
    *is_v73 = true;
    return Status::Ok();
  }
  if (version != 0x0100) {
    return Status::Corruption("'" + path + "': unknown MAT-file version " +
                              std::to_string(version) + " (expected 256 = 0x0100 for v5)");
  }
  // Inflated variables may hold at most max_samples 8-byte values plus their headers.
  const uint64_t max_inflated = uint64_t{8} * max_samples + (1 << 20);
  uint64_t offset = kMatHeaderBytes;
  int elements = 0;
  while (offset < size) {
    const std::string where = "'" + path + "': element at byte " + std::to_string(offset);
    if (size - offset < 8) {
      return Status::Corruption(where + " is truncated: " + std::to_string(size - offset) +
                                " stray bytes where an 8-byte tag must be");
    }
    unsigned char tag[8];
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(tag), 8)) return Status::IoError(where + ": read failed");
    const uint32_t type = ReadU32(tag, le);
    const uint64_t bytes = ReadU32(tag + 4, le);
    if (type != kMiMatrix && type != kMiCompressed) {
      return Status::Corruption(where + " has data type " + std::to_string(type) +
                                ", not miMATRIX (14) or miCOMPRESSED (15)");
    }
    if (bytes > size - offset - 8) {
      return Status::Corruption(where + " is truncated: it needs " + std::to_string(bytes) +
                                " bytes but only " + std::to_string(size - offset - 8) + " remain");
    }
    if (type == kMiCompressed) {
      BDX_RETURN_IF_ERROR(CheckCompressedElement(in, offset + 8, bytes, le, max_inflated, where));
    } else {
      std::vector<unsigned char> prefix(
          static_cast<size_t>(std::min<uint64_t>(bytes, kPrefixBytes)));
      if (!in.read(reinterpret_cast<char*>(prefix.data()),
                   static_cast<std::streamsize>(prefix.size()))) {
        return Status::IoError(where + ": read failed");
      }
      BDX_RETURN_IF_ERROR(CheckMatrixPayload(prefix, bytes, le, where));
    }
    uint64_t next = offset + 8 + bytes;
    if (type == kMiMatrix && next % 8 != 0) next += 8 - next % 8;  // uncompressed: 8-aligned
    offset = next;
    ++elements;
  }
  if (elements == 0) return Status::Corruption("'" + path + "' holds no variables");
  return Status::Ok();
}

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

// Reads variable `name` as doubles. Its header is checked first (CheckNumericVector): matio
// allocates what the header declares when it reads the data, e.g. gigabytes for a sparse
// array whose dimensions its few bytes do not back.
Status ReadVector(const std::string& path, mat_t* mat, const std::string& name, size_t max_samples,
                  std::vector<double>* values) {
  t_matio_last_message.clear();
  {
    VarPtr info(Mat_VarReadInfo(mat, name.c_str()));
    if (!info) {
      return Status::Corruption("'" + path + "': cannot read the header of variable " + name +
                                MatioDetail());
    }
    BDX_RETURN_IF_ERROR(CheckNumericVector(path, *info, max_samples));
  }
  VarPtr var(Mat_VarRead(mat, name.c_str()));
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

}  // namespace

Status ReadMatFile(const std::string& path, const ReadOptions& options, Recording* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  uint64_t size = 0;
  BDX_RETURN_IF_ERROR(CheckRegularFile(path, &size));
  bool is_v73 = false;
  BDX_RETURN_IF_ERROR(CheckMatStructure(path, size, options.max_samples, &is_v73));

  InstallMatioLogger();
  std::lock_guard<std::mutex> lock(g_matio_mutex);
  t_matio_last_message.clear();
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    return Status::Corruption("'" + path + "': matio cannot open it as a MAT file" +
                              (is_v73 ? " (v7.3/HDF5 files need matio built with HDF5)" : "") +
                              MatioDetail());
  }

  // One pass over the variable headers (no data): find the channel and the rpm variables.
  std::string channel = options.channel;
  for (char& c : channel) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const std::string suffix = "_" + channel + "_time";
  std::vector<std::string> all_names;
  std::vector<VarInfo> candidates;
  std::vector<VarInfo> rpm_vars;
  for (;;) {
    VarPtr info(Mat_VarReadNextInfo(mat.get()));
    if (!info) break;
    const std::string name = info->name ? info->name : "";
    all_names.push_back(name);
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
  if (candidates.empty()) {
    std::string present;
    for (const std::string& n : all_names) present += (present.empty() ? "" : ", ") + n;
    return Status::NotFound("'" + path + "' has no variable X<nnn>" + suffix + " (channel " +
                            options.channel + "); variables present: " + present);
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
  rec.sample_rate_hz = options.sample_rate_hz;  // .mat files carry no rate
  *out = std::move(rec);
  return Status::Ok();
}

}  // namespace bdx
