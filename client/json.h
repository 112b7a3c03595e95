// A minimal streaming JSON writer for the client's --json output (one line per object).
// Numbers are written with up to 17 significant digits; NaN / inf become null.
//
// Thread-safety: a JsonWriter is a plain value; use one per thread.
#ifndef LCPLAN_CLIENT_JSON_H_
#define LCPLAN_CLIENT_JSON_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lcplan::client {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  // The key of the next value inside an object.
  JsonWriter& Key(std::string_view key);
  JsonWriter& String(std::string_view value);
  JsonWriter& Number(double value);
  JsonWriter& Int(int64_t value);
  JsonWriter& Uint(uint64_t value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();
  // An array of numbers.
  JsonWriter& Numbers(const std::vector<double>& values);

  const std::string& str() const { return out_; }

 private:
  void Separate();
  std::string out_;
  // One entry per open container: true once it holds an element.
  std::vector<bool> has_element_;
  bool after_key_ = false;
};

// `s` as a JSON string literal, quotes included.
std::string JsonQuote(std::string_view s);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_JSON_H_
