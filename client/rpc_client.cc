#include "client/rpc_client.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "cli/command_line.h"

namespace bdx {

std::shared_ptr<grpc::Channel> MakeChannel(const ClientOptions& options) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 * 1024 * 1024);
  args.SetMaxSendMessageSize(64 * 1024 * 1024);
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!options.tls_ca.empty() || !options.tls_cert.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options.tls_ca;  // empty: the system roots
    ssl.pem_cert_chain = options.tls_cert;
    ssl.pem_private_key = options.tls_key;
    creds = grpc::SslCredentials(ssl);
  }
  return grpc::CreateCustomChannel(options.server, creds, args);
}

bool WaitReachable(grpc::Channel* channel, const ClientOptions& options, std::ostream& err) {
  const double wait_s = std::min(options.timeout_s, 10.0);
  auto deadline = std::chrono::system_clock::now() +
                  std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000));
  if (channel->WaitForConnected(deadline)) return true;
  err << "diagctl: cannot reach diagd at " << options.server << " (waited " << wait_s
      << " s); is it running? (--server HOST:PORT or BEARINGDX_SERVER)\n";
  return false;
}

std::shared_ptr<grpc::Channel> Connect(const ClientOptions& options, std::ostream& err) {
  std::shared_ptr<grpc::Channel> channel = MakeChannel(options);
  return WaitReachable(channel.get(), options, err) ? channel : nullptr;
}

bool LoadClientSecrets(const std::string& token_file, const std::string& tls_ca_file,
                       const std::string& tls_cert_file, const std::string& tls_key_file,
                       ClientOptions* options, std::ostream& err) {
  auto read = [&](const std::string& path, const char* flag, std::string* out) {
    if (path.empty()) return true;
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    if (in) ss << in.rdbuf();
    *out = ss.str();
    if (!in || out->empty()) {
      err << "diagctl: " << flag << " " << path << ": cannot read (or empty)\n";
      return false;
    }
    return true;
  };
  if (!read(token_file, "--token-file", &options->token)) return false;
  while (!options->token.empty() && std::isspace(static_cast<unsigned char>(options->token.back())))
    options->token.pop_back();
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    err << "diagctl: --tls-cert and --tls-key must be given together\n";
    return false;
  }
  return read(tls_ca_file, "--tls-ca", &options->tls_ca) &&
         read(tls_cert_file, "--tls-cert", &options->tls_cert) &&
         read(tls_key_file, "--tls-key", &options->tls_key);
}

void PrepareContext(grpc::ClientContext* context, const ClientOptions& options) {
  if (!options.token.empty()) context->AddMetadata("authorization", "Bearer " + options.token);
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000)));
}

int ExitCodeForStatus(const grpc::Status& status) {
  if (status.ok()) return kExitOk;
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE) return kExitUnreachable;
  return kExitFailure;
}

std::string FormatStatus(const grpc::Status& status) {
  static const char* kNames[] = {"OK",
                                 "CANCELLED",
                                 "UNKNOWN",
                                 "INVALID_ARGUMENT",
                                 "DEADLINE_EXCEEDED",
                                 "NOT_FOUND",
                                 "ALREADY_EXISTS",
                                 "PERMISSION_DENIED",
                                 "RESOURCE_EXHAUSTED",
                                 "FAILED_PRECONDITION",
                                 "ABORTED",
                                 "OUT_OF_RANGE",
                                 "UNIMPLEMENTED",
                                 "INTERNAL",
                                 "UNAVAILABLE",
                                 "DATA_LOSS",
                                 "UNAUTHENTICATED"};
  int c = static_cast<int>(status.error_code());
  std::string name = (c >= 0 && c <= 16) ? kNames[c] : "CODE_" + std::to_string(c);
  return status.error_message().empty() ? name : name + ": " + status.error_message();
}

}  // namespace bdx
