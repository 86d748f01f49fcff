// diagctl's connection to diagd: channel, reachability check, deadlines, exit codes.
#ifndef BEARINGDX_CLIENT_RPC_CLIENT_H_
#define BEARINGDX_CLIENT_RPC_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <ostream>
#include <string>

namespace bdx {

struct ClientOptions {
  std::string server = "127.0.0.1:50051";  // HOST:PORT of diagd
  double timeout_s = 30;                   // deadline of each RPC, s
  std::string token;                       // sent as "authorization: Bearer <token>" when not empty
  std::string tls_ca;    // PEM CA bundle to trust; TLS is on when this or tls_cert is set
  std::string tls_cert;  // PEM client certificate chain (mTLS), with tls_key
  std::string tls_key;   // PEM client private key
};

// Reads the files named by --token-file / --tls-ca / --tls-cert / --tls-key into `options`
// (token trailing whitespace dropped). False with a message on `err` when one is unreadable.
bool LoadClientSecrets(const std::string& token_file, const std::string& tls_ca_file,
                       const std::string& tls_cert_file, const std::string& tls_key_file,
                       ClientOptions* options, std::ostream& err);

// A channel (TLS when options ask for it, else insecure) with message limits large enough for a 10
// s window at 200 kHz.
std::shared_ptr<grpc::Channel> MakeChannel(const ClientOptions& options);

// Waits (up to min(timeout, 10 s)) for the channel to connect. False, with a message on
// `err`, when the server cannot be reached (the caller exits kExitUnreachable).
bool WaitReachable(grpc::Channel* channel, const ClientOptions& options, std::ostream& err);

// MakeChannel + WaitReachable: how every server command connects (TLS and message limits
// from `options`; the bearer token goes on each call through PrepareContext). nullptr, with
// the message on `err`, when diagd cannot be reached: the command exits kExitUnreachable.
std::shared_ptr<grpc::Channel> Connect(const ClientOptions& options, std::ostream& err);

// Sets the per-RPC deadline and the bearer token (when any) from options.
void PrepareContext(grpc::ClientContext* context, const ClientOptions& options);

// kExitUnreachable for UNAVAILABLE (and a deadline that passed before any answer), else
// kExitFailure (kExitOk for OK).
int ExitCodeForStatus(const grpc::Status& status);

// "INVALID_ARGUMENT: window.samples is empty".
std::string FormatStatus(const grpc::Status& status);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_RPC_CLIENT_H_
