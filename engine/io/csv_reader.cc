// CSV reader: one numeric column, or a header naming several; an optional time column
// (time_s, time or t, in seconds).
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/file_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

// Relative tolerance on each time step against the mean step: covers times printed with ~6
// significant digits while still catching a dropped sample (a 100 % jump).
constexpr double kTimeStepTolerance = 0.01;
// Derived rates this close (relative) to an integer are taken as that integer: undoes the
// rounding of printed times, e.g. 11999.9999999997 -> 12000 Hz.
constexpr double kIntegerRateSnap = 1e-9;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> Split(std::string_view line, char delimiter) {
  std::vector<std::string_view> fields;
  for (;;) {
    const size_t at = line.find(delimiter);
    fields.push_back(Trim(line.substr(0, at)));
    if (at == std::string_view::npos) return fields;
    line.remove_prefix(at + 1);
  }
}

std::string Unquote(std::string_view s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
    s = s.substr(1, s.size() - 2);
  }
  return std::string(Trim(s));
}

// Parses a whole field as a double; false for anything else (empty, text, trailing junk).
bool ParseDouble(std::string_view s, double* value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

Status ReadCsvFile(const std::string& path, const ReadOptions& options, Recording* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  uint64_t size = 0;
  BDX_RETURN_IF_ERROR(CheckRegularFile(path, &size));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError("'" + path + "': cannot open for reading");

  char delimiter = 0;               // decided on the first non-comment line
  std::vector<std::string> header;  // empty when the file has none
  size_t columns = 0;
  int value_column = -1;  // 0-based index of the signal column
  int time_column = -1;
  std::vector<double> values;
  std::vector<double> times;
  double shaft_speed_rpm = 0;  // from a "# shaft_speed_rpm: R" comment, else unknown
  std::string line;
  size_t line_number = 0;
  const std::string where = "'" + path + "' line ";

  while (std::getline(in, line)) {
    ++line_number;
    std::string_view text = line;
    if (line_number == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // BOM
    if (const size_t hash = text.find('#'); hash != std::string_view::npos) {
      double rpm = 0;  // "# shaft_speed_rpm: R", as WriteSignalFile writes it
      if (FindShaftSpeedTag(text.substr(hash), &rpm)) shaft_speed_rpm = rpm;
      text = text.substr(0, hash);
    }
    text = Trim(text);
    if (text.empty()) continue;
    if (delimiter == 0) {
      delimiter = text.find(',') != std::string_view::npos    ? ','
                  : text.find('\t') != std::string_view::npos ? '\t'
                  : text.find(';') != std::string_view::npos  ? ';'
                                                              : ',';
    }
    const std::vector<std::string_view> fields = Split(text, delimiter);

    if (columns == 0) {  // first content line: header or data?
      columns = fields.size();
      bool numeric = true;
      double unused;
      for (std::string_view f : fields) numeric = numeric && ParseDouble(f, &unused);
      if (!numeric) {
        for (std::string_view f : fields) header.push_back(Unquote(f));
      }
      // Column choice (see signal_file.h).
      const std::string want = AsciiLower(options.channel);
      for (size_t i = 0; i < header.size(); ++i) {
        const std::string name = AsciiLower(header[i]);
        if (name == "time_s" || name == "time" || name == "t") time_column = static_cast<int>(i);
        if (name == want && value_column < 0) value_column = static_cast<int>(i);
      }
      if (value_column < 0) {
        int index = -1;
        const auto [end, ec] = std::from_chars(want.data(), want.data() + want.size(), index);
        if (ec == std::errc() && end == want.data() + want.size()) {
          if (index < 0 || static_cast<size_t>(index) >= columns) {
            return Status::NotFound("'" + path + "' has " + std::to_string(columns) +
                                    " column(s); column index " + options.channel +
                                    " does not exist");
          }
          value_column = index;
        } else if (options.channel == ReadOptions().channel) {
          for (size_t i = 0; i < header.size(); ++i) {
            if (AsciiLower(header[i]) == "acceleration_g") value_column = static_cast<int>(i);
          }
          for (int i = static_cast<int>(columns) - 1; value_column < 0 && i >= 0; --i) {
            if (i != time_column) value_column = i;
          }
          if (value_column < 0) {
            return Status::Corruption("'" + path + "' has only a time column, no signal");
          }
        } else {
          std::string present;
          for (const std::string& h : header) present += (present.empty() ? "" : ", ") + h;
          return Status::NotFound(
              "'" + path + "' has no column named '" + options.channel + "'" +
              (header.empty() ? " (it has no header)" : "; columns: " + present));
        }
      }
      if (!header.empty()) continue;
    }

    if (fields.size() != columns) {
      return Status::Corruption(where + std::to_string(line_number) + " has " +
                                std::to_string(fields.size()) + " fields, expected " +
                                std::to_string(columns) + " like the first row");
    }
    double chosen = 0, time = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      double v;
      if (!ParseDouble(fields[i], &v)) {
        return Status::Corruption(where + std::to_string(line_number) + " column " +
                                  std::to_string(i + 1) + ": '" + std::string(fields[i]) +
                                  "' is not a number");
      }
      if (!std::isfinite(v)) {
        return Status::Corruption(where + std::to_string(line_number) + " column " +
                                  std::to_string(i + 1) + ": '" + std::string(fields[i]) + "' is " +
                                  (std::isnan(v) ? "NaN" : "infinite") +
                                  "; only finite values are allowed");
      }
      if (static_cast<int>(i) == value_column) chosen = v;
      if (static_cast<int>(i) == time_column) time = v;
    }
    if (values.size() >= options.max_samples) {
      return Status::InvalidArgument("'" + path + "' has more than ReadOptions::max_samples = " +
                                     std::to_string(options.max_samples) + " rows");
    }
    values.push_back(chosen);
    if (time_column >= 0) times.push_back(time);
  }
  if (in.bad()) return Status::IoError("'" + path + "': read failed");
  if (values.empty()) return Status::Corruption("'" + path + "' holds no data rows");

  Recording rec;
  rec.sample_rate_hz = options.sample_rate_hz;
  if (time_column >= 0) {
    if (times.size() < 2) {
      return Status::Corruption("'" + path +
                                "': a time_s column needs at least 2 rows to give "
                                "the sample rate");
    }
    const double span_s = times.back() - times.front();
    const double step_s = span_s / static_cast<double>(times.size() - 1);
    if (!(step_s > 0)) {
      return Status::Corruption("'" + path + "': time_s does not increase");
    }
    for (size_t i = 1; i < times.size(); ++i) {
      const double dt = times[i] - times[i - 1];
      if (std::abs(dt - step_s) > kTimeStepTolerance * step_s) {
        return Status::Corruption("'" + path + "': time_s is not uniformly spaced: step " +
                                  std::to_string(dt) + " s before data row " +
                                  std::to_string(i + 1) + " differs from the mean step " +
                                  std::to_string(step_s) + " s by more than 1 %");
      }
    }
    double rate = 1.0 / step_s;
    if (std::abs(rate - std::round(rate)) <= kIntegerRateSnap * rate) rate = std::round(rate);
    rec.sample_rate_hz = rate;
  }
  rec.samples_g = std::move(values);
  rec.shaft_speed_rpm = shaft_speed_rpm;
  rec.variable = header.empty() ? "column " + std::to_string(value_column + 1)
                                : header[static_cast<size_t>(value_column)];
  *out = std::move(rec);
  return Status::Ok();
}

}  // namespace bdx
