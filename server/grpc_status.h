// Mapping between bdx::Status (the engine's errors) and gRPC status codes.
#ifndef BEARINGDX_SERVER_GRPC_STATUS_H_
#define BEARINGDX_SERVER_GRPC_STATUS_H_

#include <grpcpp/grpcpp.h>

#include <string>

#include "engine/core/status.h"

namespace bdx {

// bdx::Status → grpc::Status with the same message.
grpc::Status ToGrpcStatus(const Status& s);
// "OK", "INVALID_ARGUMENT", ...
std::string GrpcCodeName(grpc::StatusCode code);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_GRPC_STATUS_H_
