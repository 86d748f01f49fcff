#include "engine/store/rows_checksum.h"

#include <cstdio>
#include <cstring>

#include "engine/store/database.h"

namespace bdx {

void RowsChecksum::AddBytes(const void* p, size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (size_t i = 0; i < n; ++i) {
    h_ ^= b[i];
    h_ *= 1099511628211ull;
  }
}

void RowsChecksum::AddDouble(double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  AddInt(static_cast<int64_t>(bits));
}

void RowsChecksum::AddInt(int64_t v) {
  unsigned char le[8];
  for (int i = 0; i < 8; ++i)
    le[i] = static_cast<unsigned char>(static_cast<uint64_t>(v) >> (8 * i));
  AddBytes(le, sizeof le);
}

void RowsChecksum::AddCondition(const ConditionInfo& c) {
  AddInt(-1);  // separates conditions from rows
  AddDouble(c.shaft_speed_rpm);
  AddDouble(c.radial_load_n);
}

void RowsChecksum::AddRow(const RowRecord& r) {
  AddInt(r.grid_index);
  AddInt(static_cast<int64_t>(r.location));
  AddDouble(r.width_mm);
  AddDouble(r.depth_mm);
  AddInt(r.range_code);
  AddInt(static_cast<int64_t>(r.seed));
  for (double v : {r.indices.impulse_factor, r.indices.margin_factor, r.indices.mean_frequency,
                   r.indices.spectral_skewness, r.indices.spectral_kurtosis, r.indices.rms_ratio,
                   r.envelope.bpfo, r.envelope.bpfi, r.envelope.bpfi_sidebands, r.envelope.bsf2,
                   r.envelope.ftf, r.envelope.shaft}) {
    AddDouble(v);
  }
  // Only when set, so that every build sealed before schema 7 (all at 0) verifies unchanged.
  if (r.angle_deg != 0) AddDouble(r.angle_deg);
}

std::string RowsChecksum::Hex() const {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h_));
  return hex;
}

}  // namespace bdx
