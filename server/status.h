// The one place where a failure becomes a grpc::Status.
#ifndef LCPLAN_SERVER_STATUS_H_
#define LCPLAN_SERVER_STATUS_H_

#include "absl/status/status.h"
#include "grpcpp/support/status.h"

namespace lcplan::server {

// Maps an absl::Status from the core or the server's own checks to the grpc::Status sent to the
// client, keeping the message. absl and gRPC share the canonical code numbering, so the code
// carries over; an unknown code becomes UNKNOWN. Callers phrase a server-side fault (e.g. a
// planner trajectory failing validation) as kInternal before calling this, and request faults
// keep the core's INVALID_ARGUMENT / NOT_FOUND / FAILED_PRECONDITION.
grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_STATUS_H_
