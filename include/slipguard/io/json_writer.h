#pragma once
// A JSON object built key by key, in insertion order (summary.json, `evaluate` output).
// Numbers are written with 10 significant digits; NaN and infinities become null.
#include <string>
#include <utility>
#include <vector>

namespace slipguard::io {

class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, int value);
  JsonObject& add(const std::string& key, std::size_t value);
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add(const std::string& key, const JsonObject& value);
  JsonObject& add(const std::string& key, const std::vector<JsonObject>& values);
  bool empty() const { return entries_.empty(); }
  /// The object as text; `indent` spaces per level (0: one line).
  std::string str(int indent = 2) const;

 private:
  std::string render(int indent, int level) const;
  // Each value is pre-rendered unless it is a nested object or array (kept for indentation).
  struct Entry {
    std::string key, text;
    std::vector<JsonObject> children;
    enum class Kind { Scalar, Object, Array } kind = Kind::Scalar;
  };
  std::vector<Entry> entries_;
};

/// `text` as a JSON string literal, with quotes and escapes.
std::string jsonQuote(const std::string& text);

}  // namespace slipguard::io
