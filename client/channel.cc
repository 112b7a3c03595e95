#include "client/channel.h"

#include <sstream>
#include <vector>

#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"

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

}  // namespace

std::string ChannelTarget(const std::string& servers, std::string* error) {
  const std::vector<std::string> parts = Split(servers, ',');
  if (parts.empty()) {
    *error = "--server is empty";
    return "";
  }
  if (parts.size() == 1) return parts[0];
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

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& servers, std::string* error) {
  const std::string target = ChannelTarget(servers, error);
  if (target.empty()) return nullptr;
  grpc::ChannelArguments args;
  args.SetLoadBalancingPolicyName("round_robin");
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  args.SetMaxReceiveMessageSize(64 * 1024 * 1024);
  return grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
}

}  // namespace lcplan::client
