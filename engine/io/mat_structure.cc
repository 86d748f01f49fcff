// The byte-level check of a MAT file (v5 layout) before matio reads it: matio trusts the
// sizes inside a file, so a damaged one could make it read past the end.
#include "engine/io/mat_structure.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <span>
#include <vector>

namespace bdx {
namespace internal {
namespace {

constexpr size_t kMatHeaderBytes = 128;
constexpr uint32_t kMiMatrix = 14;
constexpr uint32_t kMiCompressed = 15;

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

// Struct nesting accepted (bearing.gs is depth 1), and the struct class (mxSTRUCT_CLASS).
constexpr int kMaxStructDepth = 8;
constexpr uint32_t kMxStructClass = 2;

using Bytes = std::span<const unsigned char>;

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
bool ReadSubTag(Bytes prefix, uint64_t pos, bool le, SubTag* t) {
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
// arrays are checked in depth: they are the ones whose data we read. *mx_class gets the array
// class: a struct's fields need the whole payload (CheckStructFields).
Status CheckMatrixPayload(Bytes prefix, uint64_t payload_bytes, bool le, const std::string& where,
                          uint32_t* mx_class_out) {
  auto bad = [&](const std::string& why) { return Status::Corruption(where + ": " + why); };
  SubTag flags, dims, name, real;
  if (!ReadSubTag(prefix, 0, le, &flags) || flags.type != 6 || flags.bytes != 8 ||
      flags.data + 8 > prefix.size()) {
    return bad("array flags sub-element is missing or malformed");
  }
  const uint32_t mx_class = ReadU32(&prefix[flags.data], le) & 0xFF;
  *mx_class_out = mx_class;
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
    if (mx_class != 5 && count > payload_bytes) {  // (a struct's fields take 8 bytes or more)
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

// Checks every field of a struct array whose whole miMATRIX payload is `p`: the field-name
// sub-elements, then one miMATRIX per element and field, each inside the payload and checked
// as a top-level variable is (recursively for nested structs, up to kMaxStructDepth).
Status CheckStructFields(Bytes p, bool le, const std::string& where, int depth) {
  auto bad = [&](const std::string& why) { return Status::Corruption(where + ": " + why); };
  if (depth > kMaxStructDepth) {
    return bad("structs nested deeper than " + std::to_string(kMaxStructDepth));
  }
  SubTag flags, dims, name, name_length, names;
  if (!ReadSubTag(p, 0, le, &flags) || !ReadSubTag(p, flags.next, le, &dims) ||
      !ReadSubTag(p, dims.next, le, &name) || dims.data + dims.bytes > p.size()) {
    return bad("struct header is malformed");
  }
  uint64_t count = 1;
  for (uint64_t i = 0; i < dims.bytes / 4; ++i) {
    count *= ReadU32(&p[dims.data + 4 * i], le);  // CheckMatrixPayload bounded each
  }
  if (!ReadSubTag(p, name.next, le, &name_length) || name_length.type != 5 ||
      name_length.bytes != 4 || name_length.data + 4 > p.size()) {
    return bad("struct field-name length sub-element is missing or malformed");
  }
  const uint64_t length = ReadU32(&p[name_length.data], le);
  if (!ReadSubTag(p, name_length.next, le, &names) || names.type != 1 ||
      names.data + names.bytes > p.size() || length == 0 || length > kMaxNameBytes ||
      names.bytes % length != 0) {
    return bad("struct field names sub-element is missing or malformed");
  }
  const uint64_t fields = names.bytes / length;
  if (fields != 0 && count > (p.size() / 8) / fields) {
    return bad("struct of " + std::to_string(count) + " elements x " + std::to_string(fields) +
               " fields cannot fit in its " + std::to_string(p.size()) + " bytes");
  }
  uint64_t pos = names.next;
  for (uint64_t k = 0; k < count * fields; ++k) {
    const std::string field = where + ", field " + std::to_string(k % fields + 1) + " of element " +
                              std::to_string(k / fields + 1);
    if (pos + 8 > p.size()) return Status::Corruption(field + " is missing");
    const uint32_t type = ReadU32(&p[pos], le);
    const uint64_t bytes = ReadU32(&p[pos + 4], le);
    if (type != kMiMatrix) {
      return Status::Corruption(field + " has data type " + std::to_string(type) +
                                ", not miMATRIX (14)");
    }
    if (bytes > p.size() - pos - 8) return Status::Corruption(field + " runs past its struct");
    if (bytes > 0) {  // 0: an empty field
      const Bytes payload = p.subspan(pos + 8, bytes);
      uint32_t mx_class = 0;
      BDX_RETURN_IF_ERROR(CheckMatrixPayload(payload, bytes, le, field, &mx_class));
      if (mx_class == kMxStructClass) {
        BDX_RETURN_IF_ERROR(CheckStructFields(payload, le, field, depth + 1));
      }
    }
    pos += 8 + ((bytes + 7) / 8) * 8;
  }
  return Status::Ok();
}

// Inflates a miCOMPRESSED element completely (streaming; keeps the first `keep` bytes) and
// checks the miMATRIX inside it (a struct's fields on a second pass that keeps everything).
// `max_inflated` bounds the work on a hostile file.
Status CheckCompressedElement(std::ifstream& in, uint64_t offset, uint64_t bytes, bool le,
                              uint64_t max_inflated, const std::string& where,
                              uint64_t keep = kPrefixBytes + 8) {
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
    const size_t kept = static_cast<size_t>(
        std::min<uint64_t>(produced, keep - std::min<uint64_t>(prefix.size(), keep)));
    prefix.insert(prefix.end(), output.begin(), output.begin() + kept);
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
  uint32_t mx_class = 0;
  BDX_RETURN_IF_ERROR(CheckMatrixPayload(prefix, payload, le, where, &mx_class));
  if (mx_class != kMxStructClass) return Status::Ok();
  if (prefix.size() < payload) {  // the first pass kept only the header
    return CheckCompressedElement(in, offset, bytes, le, max_inflated, where, payload + 8);
  }
  return CheckStructFields(Bytes(prefix.data(), static_cast<size_t>(payload)), le, where, 1);
}

}  // namespace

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
      uint32_t mx_class = 0;
      BDX_RETURN_IF_ERROR(CheckMatrixPayload(prefix, bytes, le, where, &mx_class));
      if (mx_class == kMxStructClass) {  // the fields: the whole variable (inside the file)
        if (bytes > max_inflated) {
          return Status::InvalidArgument(where + ": a struct of " + std::to_string(bytes) +
                                         " bytes, beyond ReadOptions::max_samples");
        }
        std::vector<unsigned char> all(static_cast<size_t>(bytes));
        in.seekg(static_cast<std::streamoff>(offset + 8));
        if (!in.read(reinterpret_cast<char*>(all.data()), static_cast<std::streamsize>(bytes))) {
          return Status::IoError(where + ": read failed");
        }
        BDX_RETURN_IF_ERROR(CheckStructFields(all, le, where, 1));
      }
    }
    uint64_t next = offset + 8 + bytes;
    if (type == kMiMatrix && next % 8 != 0) next += 8 - next % 8;  // uncompressed: 8-aligned
    offset = next;
    ++elements;
  }
  if (elements == 0) return Status::Corruption("'" + path + "' holds no variables");
  return Status::Ok();
}

}  // namespace internal
}  // namespace bdx
