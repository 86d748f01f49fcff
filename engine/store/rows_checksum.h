// The checksum sealed into every complete build: FNV-1a (64 bit) over its conditions and
// rows in a canonical order and encoding (condition by speed and load, rows by grid index;
// numbers as their IEEE-754 bits). Any change of a stored value, a lost or an added row
// changes it. It detects damage, not tampering (whoever can write the file can recompute it).
#ifndef BEARINGDX_ENGINE_STORE_ROWS_CHECKSUM_H_
#define BEARINGDX_ENGINE_STORE_ROWS_CHECKSUM_H_

#include <cstdint>
#include <string>

namespace bdx {

struct ConditionInfo;
struct RowRecord;

class RowsChecksum {
 public:
  // Call for each condition in ListConditions order, then for each of its rows in ReadRows
  // order.
  void AddCondition(const ConditionInfo& c);
  void AddRow(const RowRecord& r);
  // 16 lower-case hex digits.
  std::string Hex() const;

 private:
  void AddBytes(const void* p, size_t n);
  void AddDouble(double v);
  void AddInt(int64_t v);
  uint64_t h_ = 1469598103934665603ull;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_STORE_ROWS_CHECKSUM_H_
