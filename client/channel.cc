#include "client/channel.h"

#include <chrono>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <vector>

#include "client/default_service_config.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "grpcpp/support/validate_service_config.h"
#include "nlohmann/json.hpp"

namespace lcplan::client {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool IsIpv4Literal(const std::string& host) {
  int dots = 0;
  for (char c : host) {
    if (c == '.') {
      ++dots;
    } else if (c < '0' || c > '9') {
      return false;
    }
  }
  return dots == 3;
}

// The whole file, or false with *error naming the flag and the file.
bool ReadFile(const char* flag, const std::string& path, std::string* out, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in || text.str().empty()) {
    *error = std::string(flag) + " " + path + ": cannot read the file (or it is empty)";
    return false;
  }
  *out = text.str();
  return true;
}

std::shared_ptr<grpc::ChannelCredentials> Credentials(const ChannelOptions& o, std::string* error) {
  if (o.tls_ca.empty() && o.tls_cert.empty() && o.tls_key.empty()) {
    return grpc::InsecureChannelCredentials();
  }
  if (o.tls_ca.empty()) {
    *error = "--tls-cert/--tls-key need --tls-ca (the CA that signed the server's certificate)";
    return nullptr;
  }
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    *error = "--tls-cert and --tls-key go together (mutual TLS)";
    return nullptr;
  }
  grpc::SslCredentialsOptions ssl;
  if (!ReadFile("--tls-ca", o.tls_ca, &ssl.pem_root_certs, error)) return nullptr;
  if (!o.tls_cert.empty() && (!ReadFile("--tls-cert", o.tls_cert, &ssl.pem_cert_chain, error) ||
                              !ReadFile("--tls-key", o.tls_key, &ssl.pem_private_key, error))) {
    return nullptr;
  }
  return grpc::SslCredentials(ssl);
}

}  // namespace

void SetDeadlineMs(grpc::ClientContext* ctx, double ms) {
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::microseconds(static_cast<int64_t>(ms * 1e3)));
}

const char* DefaultServiceConfig() { return kDefaultServiceConfig; }

std::string ChannelTarget(const std::string& servers, std::string* error) {
  const std::vector<std::string> parts = Split(servers, ',');
  if (parts.empty()) {
    *error = "--server is empty";
    return "";
  }
  // localhost is the loopback address (RFC 6761), resolved here: gRPC's own DNS client asks a DNS
  // server even for it and fails where none answers (a pod's exec probe, an offline host).
  if (parts.size() == 1) {
    return parts[0].rfind("localhost:", 0) == 0 ? "ipv4:127.0.0.1" + parts[0].substr(9) : parts[0];
  }
  bool v6 = false;
  std::string target;
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string part = parts[i];
    const size_t colon = part.rfind(':');
    if (colon == std::string::npos || part.find("://") != std::string::npos) {
      *error = "--server list entry \"" + part + "\" is not IP:port";
      return "";
    }
    std::string host = part.substr(0, colon);
    if (host == "localhost") host = "127.0.0.1";
    const bool is_v6 = host.size() > 2 && host.front() == '[' && host.back() == ']';
    if (!is_v6 && !IsIpv4Literal(host)) {
      *error = "--server list entry \"" + part +
               "\": a list needs IP addresses (use one dns:/// name to balance over a DNS name)";
      return "";
    }
    if (i > 0 && is_v6 != v6) {
      *error = "--server list mixes IPv4 and IPv6 addresses";
      return "";
    }
    v6 = is_v6;
    target += (i == 0 ? "" : ",") + host + part.substr(colon);
  }
  return (v6 ? "ipv6:" : "ipv4:") + target;
}

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& servers,
                                           const ChannelOptions& options, std::string* error) {
  const std::string target = ChannelTarget(servers, error);
  if (target.empty()) return nullptr;
  grpc::ChannelArguments args;
  if (options.service_config != "none") {
    std::string json = kDefaultServiceConfig;
    if (!options.service_config.empty() &&
        !ReadFile("--service-config", options.service_config, &json, error)) {
      return nullptr;
    }
    const std::string invalid = grpc::experimental::ValidateServiceConfigJSON(json);
    if (!invalid.empty()) {
      *error =
          "--service-config " +
          (options.service_config.empty() ? std::string("(built in)") : options.service_config) +
          ": " + invalid;
      return nullptr;
    }
    args.SetServiceConfigJSON(json);
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = Credentials(options, error);
  if (credentials == nullptr) return nullptr;
  // A server certificate for localhost still verifies when ChannelTarget turned the name into
  // the loopback address.
  if (!options.tls_ca.empty() && servers.rfind("localhost:", 0) == 0 &&
      servers.find(',') == std::string::npos) {
    args.SetSslTargetNameOverride("localhost");
  }
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  args.SetMaxReceiveMessageSize(64 * 1024 * 1024);
  return grpc::CreateCustomChannel(target, credentials, args);
}

int ServiceConfigMaxAttempts(const ChannelOptions& options) {
  if (options.service_config == "none") return 1;
  std::string text = kDefaultServiceConfig, error;
  if (!options.service_config.empty() &&
      !ReadFile("--service-config", options.service_config, &text, &error)) {
    return 1;
  }
  const nlohmann::json config = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  int most = 1;
  if (!config.is_object() || !config.contains("methodConfig")) return most;
  for (const nlohmann::json& method : config["methodConfig"]) {
    if (!method.is_object() || !method.contains("retryPolicy")) continue;
    const nlohmann::json& policy = method["retryPolicy"];
    if (!policy.is_object() || !policy.contains("maxAttempts")) continue;
    const nlohmann::json& attempts = policy["maxAttempts"];
    if (attempts.is_number_integer()) most = std::max(most, std::min(attempts.get<int>(), 5));
  }
  return most;
}

std::string ConnectionHint(const grpc::Status& status, const ChannelOptions& options) {
  if (status.error_code() != grpc::StatusCode::UNAVAILABLE) return "";
  std::string message = status.error_message();
  std::transform(message.begin(), message.end(), message.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto has = [&message](const char* part) { return message.find(part) != std::string::npos; };
  // What a peer that speaks the other protocol (or refuses the certificate) looks like.
  if (!has("handshake") && !has("ssl") && !has("socket closed") && !has("connection reset")) {
    return "";
  }
  if (options.tls_ca.empty()) {
    return "hint: the server may speak TLS: pass --tls-ca FILE (the PEM CA that signed its "
           "certificate)";
  }
  return "hint: the TLS set-up failed: the server may speak plaintext (drop --tls-ca), its "
         "certificate may be signed by another CA than --tls-ca " +
         options.tls_ca +
         (options.tls_cert.empty() ? ", or it may want a client certificate (--tls-cert, --tls-key)"
                                   : ", or it may not accept --tls-cert " + options.tls_cert);
}

}  // namespace lcplan::client
