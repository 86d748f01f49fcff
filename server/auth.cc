#include "server/auth.h"

#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace bdx {

bool ConstantTimeEquals(std::string_view given, std::string_view secret) {
  if (secret.empty()) return given.empty();
  size_t diff = given.size() ^ secret.size();
  // Every byte of `given` is looked at, against the secret repeated: no early exit.
  for (size_t i = 0; i < given.size(); ++i) {
    diff |= static_cast<unsigned char>(given[i]) ^
            static_cast<unsigned char>(secret[i % secret.size()]);
  }
  return diff == 0;
}

grpc::Status CheckBearerToken(const grpc::ServerContextBase* context,
                              const std::vector<std::string>& accepted,
                              const std::string& service) {
  bool required = false;
  for (const std::string& t : accepted) required |= !t.empty();
  if (!required) return grpc::Status::OK;
  const auto& md = context->client_metadata();
  auto it = md.find("authorization");
  if (it == md.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        service + " needs the metadata 'authorization: Bearer <token>'");
  }
  const std::string_view value(it->second.data(), it->second.size());
  constexpr std::string_view kPrefix = "Bearer ";
  if (value.substr(0, kPrefix.size()) != kPrefix) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "authorization metadata must be 'Bearer <token>'");
  }
  const std::string_view given = value.substr(kPrefix.size());
  bool match = false;
  for (const std::string& t : accepted) {
    if (!t.empty()) match |= ConstantTimeEquals(given, t);  // no short cut: compare them all
  }
  if (!match) {
    return grpc::Status(grpc::StatusCode::PERMISSION_DENIED, "wrong token for " + service);
  }
  return grpc::Status::OK;
}

AdminAccess AdminAccessFor(const std::string& admin_token, const std::string& read_token) {
  if (!admin_token.empty()) return AdminAccess::kToken;
  if (!read_token.empty()) return AdminAccess::kDisabled;
  return AdminAccess::kOpen;
}

Status ReadTokenFile(const std::string& path, const std::string& flag, std::string* token,
                     std::string* warning) {
  warning->clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument(flag + " " + path + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  *token = ss.str();
  while (!token->empty() && std::isspace(static_cast<unsigned char>(token->back()))) {
    token->pop_back();
  }
  if (token->empty()) return Status::InvalidArgument(flag + " " + path + ": file is empty");
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    *warning = flag + " " + path + " has mode " + mode +
               ": other users of this machine can read the token; chmod 600 it";
  }
  return Status::Ok();
}

}  // namespace bdx
