#include "engine/io/file_util.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace bdx {

Status CheckRegularFile(const std::string& path, uint64_t* size_bytes) {
  namespace fs = std::filesystem;
  if (path.empty()) return Status::InvalidArgument("file path is empty");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) {
    return Status::NotFound("'" + path + "': no such file");
  }
  if (ec) return Status::IoError("'" + path + "': " + ec.message());
  if (st.type() == fs::file_type::directory) {
    return Status::InvalidArgument("'" + path + "' is a directory, not a recording file");
  }
  if (st.type() != fs::file_type::regular) {
    return Status::InvalidArgument("'" + path + "' is not a regular file");
  }
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) return Status::IoError("'" + path + "': " + ec.message());
  *size_bytes = size;
  return Status::Ok();
}

std::string TempPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

Status CommitTempFile(const std::string& temp_path, const std::string& final_path) {
  const int fd = ::open(temp_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const std::string err = std::strerror(errno);
    std::remove(temp_path.c_str());
    return Status::IoError("'" + temp_path + "': cannot reopen to sync: " + err);
  }
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_err = synced ? "" : std::strerror(errno);
  ::close(fd);
  if (!synced) {
    std::remove(temp_path.c_str());
    return Status::IoError("'" + temp_path + "': fsync failed: " + sync_err);
  }
  if (std::rename(temp_path.c_str(), final_path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(temp_path.c_str());
    return Status::IoError("cannot rename '" + temp_path + "' to '" + final_path + "': " + err);
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temp = TempPathFor(path);
  {
    std::ofstream o(temp, std::ios::binary);
    o << contents;
    if (!o.flush()) {
      std::remove(temp.c_str());
      return Status::IoError("'" + path + "': cannot write");
    }
  }
  return CommitTempFile(temp, path);
}

Status ReadWholeFile(const std::string& path, std::string* out) {
  uint64_t size = 0;
  BDX_RETURN_IF_ERROR(CheckRegularFile(path, &size));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) return Status::IoError("'" + path + "': cannot read");
  *out = text.str();
  return Status::Ok();
}

std::string AsciiLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool FindShaftSpeedTag(std::string_view text, double* rpm) {
  constexpr std::string_view kKey = "shaft_speed_rpm";
  const size_t at = text.find(kKey);
  if (at == std::string_view::npos) return false;
  std::string rest(text.substr(at + kKey.size()));
  size_t i = 0;
  while (i < rest.size() && (rest[i] == ' ' || rest[i] == ':' || rest[i] == '=')) ++i;
  char* end = nullptr;
  const double v = std::strtod(rest.c_str() + i, &end);
  if (end == rest.c_str() + i || !std::isfinite(v) || v <= 0) return false;
  *rpm = v;
  return true;
}

std::string ShaftSpeedTag(double rpm) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "shaft_speed_rpm: %.17g", rpm);
  return buf;
}

}  // namespace bdx
