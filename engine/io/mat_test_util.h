// Writing small MAT files with matio for the reader's tests (tests only).
#ifndef BEARINGDX_ENGINE_IO_MAT_TEST_UTIL_H_
#define BEARINGDX_ENGINE_IO_MAT_TEST_UTIL_H_

#include <gtest/gtest.h>
#include <matio.h>

#include <string>
#include <utility>
#include <vector>

#include "engine/io/signal_file.h"

namespace bdx {

// Adds one variable to an open MAT file; `rows x cols` elements of type T from `data`.
template <typename T>
inline void AddVar(mat_t* mat, const std::string& name, matio_classes cls, matio_types type,
                   std::vector<T> data, size_t rows, size_t cols,
                   matio_compression compression = MAT_COMPRESSION_NONE) {
  size_t dims[2] = {rows, cols};
  matvar_t* v = Mat_VarCreate(name.c_str(), cls, type, 2, dims, data.data(), 0);
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(Mat_VarWrite(mat, v, compression), 0);
  Mat_VarFree(v);
}

inline void AddDoubles(mat_t* mat, const std::string& name, const std::vector<double>& x,
                       matio_compression compression = MAT_COMPRESSION_NONE) {
  AddVar(mat, name, MAT_C_DOUBLE, MAT_T_DOUBLE, x, x.size(), 1, compression);
}

inline mat_t* Create(const std::string& path) {
  return Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
}

inline std::vector<double> Ramp(size_t n, double scale) {
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = scale * (static_cast<double>(i) - 3.5);
  return x;
}

// Adds a 1x1 struct `name` whose fields are column vectors of doubles.
inline void AddStruct(mat_t* mat, const std::string& name,
                      const std::vector<std::pair<std::string, std::vector<double>>>& fields,
                      matio_compression compression = MAT_COMPRESSION_NONE) {
  std::vector<const char*> names;
  names.reserve(fields.size());
  for (const auto& f : fields) names.push_back(f.first.c_str());
  size_t dims[2] = {1, 1};
  matvar_t* st =
      Mat_VarCreateStruct(name.c_str(), 2, dims, names.data(), static_cast<unsigned>(names.size()));
  ASSERT_NE(st, nullptr);
  for (const auto& [field, values] : fields) {
    size_t fdims[2] = {values.size(), 1};
    std::vector<double> copy = values;
    matvar_t* v = Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, fdims, copy.data(), 0);
    ASSERT_NE(v, nullptr);
    Mat_VarSetStructFieldByName(st, field.c_str(), 0, v);  // the struct owns it
  }
  ASSERT_EQ(Mat_VarWrite(mat, st, compression), 0);
  Mat_VarFree(st);
}

// Overwrites each byte of `bytes` from the 128-byte header on with 0x00, 0xFF and 0x7F and
// reads every copy with `options`: each must be refused with an error that is not Internal,
// or read as `samples` values. Returns how many copies were refused. `dir`: a test folder
// with Write(name, bytes) → path (engine/io/io_test_util.h).
template <typename Dir>
int ReadEveryByteOverwrite(const Dir& dir, const std::string& bytes, const ReadOptions& options,
                           size_t samples) {
  int failures = 0;
  for (size_t i = 128; i < bytes.size(); ++i) {
    for (unsigned char value : {0x00, 0xFF, 0x7F}) {
      std::string damaged = bytes;
      damaged[i] = static_cast<char>(value);
      Recording rec;
      const Status s = ReadMatFile(dir.Write("flip.mat", damaged), options, &rec);
      if (!s.ok()) {
        ++failures;
        EXPECT_NE(s.code(), Status::Code::kInternal) << "byte " << i << ": " << s.ToString();
      } else {
        EXPECT_EQ(rec.samples_g.size(), samples) << "byte " << i;
      }
    }
  }
  return failures;
}

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_IO_MAT_TEST_UTIL_H_
