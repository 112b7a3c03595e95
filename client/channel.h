// Channels to one or more lcplan servers.
//
// --server takes "host:port", a gRPC target with a scheme ("dns:///planner:50051",
// "ipv4:10.0.0.1:50051"), or a comma-separated list of IP:port ("127.0.0.1:5001,127.0.0.1:5002";
// "localhost" counts as 127.0.0.1), which becomes one channel balancing over them.
//
// Every channel carries a gRPC service config: by default deploy/service-config.json as it was at
// build time (round_robin, retries of UNAVAILABLE and RESOURCE_EXHAUSTED with backoff), or the
// file --service-config names ("none": gRPC's defaults, pick_first and no retries). With --tls-ca
// the channel is TLS (the server verified against that CA), with --tls-cert/--tls-key it also
// presents a client certificate (mutual TLS); otherwise it is plaintext.
#ifndef LCPLAN_CLIENT_CHANNEL_H_
#define LCPLAN_CLIENT_CHANNEL_H_

#include <memory>
#include <string>

#include "grpcpp/channel.h"
#include "grpcpp/client_context.h"
#include "grpcpp/support/status.h"

namespace lcplan::client {

struct ChannelOptions {
  std::string service_config;  // a JSON file; "" the built-in default; "none" no service config
  std::string tls_ca;          // PEM CA bundle that signed the server's certificate; "" plaintext
  std::string tls_cert;        // PEM client certificate chain (mutual TLS), with tls_key
  std::string tls_key;         // PEM private key of tls_cert
};

// Sets ctx's deadline `ms` milliseconds from now.
void SetDeadlineMs(grpc::ClientContext* ctx, double ms);

// The service config built in (deploy/service-config.json at build time).
const char* DefaultServiceConfig();

// The gRPC target for `servers` ("localhost:P" becomes the loopback address); empty with *error
// set when the list cannot be expressed.
std::string ChannelTarget(const std::string& servers, std::string* error);

// A channel to `servers` with the service config and credentials of `options` and client
// keepalive (60 s, within the server's tolerated ping interval). nullptr with *error set on a
// bad list, an unreadable file or an invalid service config (each named).
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& servers,
                                           const ChannelOptions& options, std::string* error);

// The most attempts the channel's service config makes of one call by itself (the largest
// methodConfig retryPolicy.maxAttempts; gRPC caps it at 5): 1 with "none", a config without a
// retryPolicy, or one that cannot be read (MakeChannel reports that).
int ServiceConfigMaxAttempts(const ChannelOptions& options);

// A hint for the line after a failed call's status when the failure looks like a TLS mismatch:
// UNAVAILABLE with "Socket closed", a reset connection or an SSL handshake error, either on a
// plaintext channel (the server may speak TLS: pass --tls-ca) or on a TLS one (the server may
// speak plaintext, its certificate may be signed by another CA, or it may want, or refuse, the
// client certificate). Empty otherwise (e.g. "Connection refused": nobody listens).
std::string ConnectionHint(const grpc::Status& status, const ChannelOptions& options);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_CHANNEL_H_
