// A tiny JSON object writer for diagctl's --json output (one object per line).
#ifndef BEARINGDX_CLI_JSON_WRITER_H_
#define BEARINGDX_CLI_JSON_WRITER_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace bdx {

// Quotes and escapes `s` as a JSON string.
std::string JsonQuote(std::string_view s);

// Builds {"k":v,...} in insertion order. Non-finite numbers are written as null.
class JsonObject {
 public:
  JsonObject& Add(std::string_view key, std::string_view value);
  JsonObject& Add(std::string_view key, const char* value) {
    return Add(key, std::string_view(value));
  }
  JsonObject& Add(std::string_view key, const std::string& value) {
    return Add(key, std::string_view(value));
  }
  JsonObject& Add(std::string_view key, double value);
  JsonObject& Add(std::string_view key, int64_t value);
  JsonObject& Add(std::string_view key, int value) { return Add(key, int64_t{value}); }
  JsonObject& Add(std::string_view key, bool value);
  // `raw_json` must already be valid JSON (an object or array built elsewhere).
  JsonObject& AddRaw(std::string_view key, std::string_view raw_json);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  void Key(std::string_view key);
  std::string body_;
};

// Builds [v,...] in insertion order.
class JsonArray {
 public:
  // `raw_json` must already be valid JSON (JsonObject::str(), a number formatted elsewhere).
  JsonArray& AddRaw(std::string_view raw_json) {
    if (!body_.empty()) body_ += ',';
    body_ += raw_json;
    return *this;
  }
  JsonArray& Add(double value);  // as JsonNumber: null when not finite
  JsonArray& Add(int64_t value);
  JsonArray& Add(int value) { return Add(int64_t{value}); }
  JsonArray& AddString(std::string_view value);  // quoted and escaped
  std::string str() const { return "[" + body_ + "]"; }

 private:
  std::string body_;
};

// "%.6g"-style number as JSON (null when not finite).
std::string JsonNumber(double v);

}  // namespace bdx

#endif  // BEARINGDX_CLI_JSON_WRITER_H_
