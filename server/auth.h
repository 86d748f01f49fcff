// Bearer-token checks of diagd's services, and the rules for the token files.
//
// Diagnosis is open unless a read token is configured (then the read or the admin token is
// needed). DatabaseAdmin needs the admin token whenever any token is configured: with a read
// token but no admin token it is disabled outright, so that configuring read access never
// leaves the database's management open to callers without credentials.
#ifndef BEARINGDX_SERVER_AUTH_H_
#define BEARINGDX_SERVER_AUTH_H_

#include <grpcpp/grpcpp.h>

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// True when `given` equals `secret`. The time taken depends on the lengths only, never on
// where the strings differ, so a caller cannot find a token byte by byte by timing.
bool ConstantTimeEquals(std::string_view given, std::string_view secret);

// Checks the "authorization: Bearer <token>" metadata against `accepted` (the tokens that
// grant access; empty entries are ignored; none left: everyone is admitted). Every accepted
// token is compared, in constant time, whichever matches. UNAUTHENTICATED when the header is
// missing or malformed, PERMISSION_DENIED when it matches none. `service` names the service
// in the message; tokens never appear in it.
grpc::Status CheckBearerToken(const grpc::ServerContextBase* context,
                              const std::vector<std::string>& accepted, const std::string& service);

// How DatabaseAdmin is guarded, from the tokens diagd was given.
enum class AdminAccess {
  kOpen,      // no token configured at all: a trusted network (loopback by default)
  kToken,     // the admin token is required
  kDisabled,  // a read token but no admin token: every DatabaseAdmin call is refused
};
AdminAccess AdminAccessFor(const std::string& admin_token, const std::string& read_token);

// Reads a token file: its content less trailing whitespace. InvalidArgument naming `flag`
// when it cannot be read or is empty. When group or others may read it (a secret any local
// user can copy), *warning says so and how to fix it; otherwise *warning is cleared.
Status ReadTokenFile(const std::string& path, const std::string& flag, std::string* token,
                     std::string* warning);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_AUTH_H_
