#include "client/experiment/results.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace lcplan::client::experiment {
namespace {

bool ReadFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

std::string DifferingKeys(const std::string& old_text, const std::string& new_text) {
  const nlohmann::json a = nlohmann::json::parse(old_text, nullptr, false);
  const nlohmann::json b = nlohmann::json::parse(new_text, nullptr, false);
  if (!a.is_object() || !b.is_object()) return "(unreadable config.json)";
  std::string keys;
  for (const auto& [k, v] : b.items()) {
    if (!a.contains(k) || a[k] != v) keys += (keys.empty() ? "" : ", ") + k;
  }
  for (const auto& [k, v] : a.items()) {
    if (!b.contains(k)) keys += (keys.empty() ? "" : ", ") + k;
  }
  return keys;
}

}  // namespace

bool PrepareOutputDir(const std::string& dir, const std::string& canonical_json,
                      std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    *error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  const std::string path = (std::filesystem::path(dir) / kConfigFile).string();
  std::string old;
  if (ReadFile(path, &old)) {
    while (!old.empty() && (old.back() == '\n' || old.back() == '\r')) old.pop_back();
    if (old == canonical_json) return true;
    *error = dir + " holds runs of a different config (differs in: " +
             DifferingKeys(old, canonical_json) +
             "); use another --out directory, or the config it was started with";
    return false;
  }
  std::ofstream out(path);
  out << canonical_json << "\n";
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

std::vector<nlohmann::json> ReadResults(const std::string& dir, std::string* error) {
  std::vector<nlohmann::json> out;
  std::string text;
  const std::string path = (std::filesystem::path(dir) / kRunsFile).string();
  if (!ReadFile(path, &text)) return out;  // no runs yet
  std::set<std::string> seen;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a partial last line
    nlohmann::json j = nlohmann::json::parse(text.substr(pos, end - pos), nullptr, false);
    pos = end + 1;
    if (!j.is_object() || !j.contains("key") || !j["key"].is_string()) continue;
    if (seen.insert(j["key"].get<std::string>()).second) out.push_back(std::move(j));
  }
  (void)error;
  return out;
}

ResultWriter::~ResultWriter() {
  if (file_) std::fclose(file_);
}

bool ResultWriter::Open(const std::string& dir, std::string* error) {
  const std::string path = (std::filesystem::path(dir) / kRunsFile).string();
  std::string text;
  if (ReadFile(path, &text) && !text.empty() && text.back() != '\n') {
    const size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    std::error_code ec;
    std::filesystem::resize_file(path, keep, ec);
    if (ec) {
      *error = "cannot cut the partial last line of " + path + ": " + ec.message();
      return false;
    }
  }
  sync::MutexLock lock(&mu_);
  file_ = std::fopen(path.c_str(), "a");
  if (!file_) {
    *error = "cannot open " + path + " for appending";
    return false;
  }
  return true;
}

bool ResultWriter::Append(const nlohmann::json& line) {
  const std::string text = line.dump() + "\n";
  sync::MutexLock lock(&mu_);
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) return false;
  if (std::fflush(file_) != 0) return false;
  return fsync(fileno(file_)) == 0;
}

}  // namespace lcplan::client::experiment
