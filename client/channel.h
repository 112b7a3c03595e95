// Channels to one or more lcplan servers.
//
// --server takes "host:port", a gRPC target with a scheme ("dns:///planner:50051",
// "ipv4:10.0.0.1:50051"), or a comma-separated list of IP:port ("127.0.0.1:5001,127.0.0.1:5002";
// "localhost" counts as 127.0.0.1), which becomes one channel balancing round_robin over them.
// Single targets use round_robin too, so a DNS name with several addresses is spread as well.
#ifndef LCPLAN_CLIENT_CHANNEL_H_
#define LCPLAN_CLIENT_CHANNEL_H_

#include <memory>
#include <string>

#include "grpcpp/channel.h"

namespace lcplan::client {

// The gRPC target for `servers`; empty with *error set when the list cannot be expressed.
std::string ChannelTarget(const std::string& servers, std::string* error);

// An insecure channel to `servers` with round_robin and client keepalive (60 s, within the
// server's tolerated ping interval). nullptr with *error set on a bad list.
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& servers, std::string* error);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_CHANNEL_H_
