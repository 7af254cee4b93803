#include "iceload/estimator/toml_reader.hpp"

#include <fmt/format.h>
#include <cmath>
#include <fstream>
#include <sstream>

namespace iceload {

const toml::table TomlTable::kEmpty{};

TomlTable::TomlTable(const toml::table& table, std::string source, std::string prefix)
    : table_(table), source_(std::move(source)), prefix_(std::move(prefix)) {}

std::string TomlTable::where(const toml::source_region& region) const {
  if (region.begin.line == 0) return source_;
  return fmt::format("{}:{}", source_, region.begin.line);
}

void TomlTable::fail(std::string_view key, const std::string& what) const {
  const toml::node* node = table_.get(key);
  const std::string loc = node ? where(node->source()) : where(table_.source());
  throw InputError(fmt::format("{}: key '{}{}': {}", loc, prefix_, key, what));
}

const toml::node* TomlTable::find(std::string_view key) {
  used_.emplace(key);
  return table_.get(key);
}

void TomlTable::read(std::string_view key, double& value, double min, double max) {
  const toml::node* node = find(key);
  if (!node) return;
  std::optional<double> v = node->value<double>();  // integers convert too
  if (!node->is_number() || !v) fail(key, "expected a number");
  if (!std::isfinite(*v)) fail(key, "must be finite");
  if (*v < min || *v > max) fail(key, fmt::format("value {} outside [{}, {}]", *v, min, max));
  value = *v;
}

void TomlTable::read(std::string_view key, int& value, int min, int max) {
  const toml::node* node = find(key);
  if (!node) return;
  if (!node->is_integer()) fail(key, "expected an integer");
  const int64_t v = *node->value<int64_t>();
  if (v < min || v > max) fail(key, fmt::format("value {} outside [{}, {}]", v, min, max));
  value = static_cast<int>(v);
}

void TomlTable::read(std::string_view key, bool& value) {
  const toml::node* node = find(key);
  if (!node) return;
  if (!node->is_boolean()) fail(key, "expected true or false");
  value = *node->value<bool>();
}

void TomlTable::read(std::string_view key, std::string& value) {
  const toml::node* node = find(key);
  if (!node) return;
  if (!node->is_string()) fail(key, "expected a string");
  value = *node->value<std::string>();
}

void TomlTable::read_vec3(std::string_view key, Vec3& value) {
  const toml::node* node = find(key);
  if (!node) return;
  const toml::array* arr = node->as_array();
  if (!arr || arr->size() != 3) fail(key, "expected an array of three numbers");
  for (int i = 0; i < 3; ++i) {
    const toml::node& e = *arr->get(static_cast<size_t>(i));
    if (!e.is_number()) fail(key, "expected an array of three numbers");
    const double v = *e.value<double>();
    if (!std::isfinite(v)) fail(key, "must be finite");
    value[i] = v;
  }
}

void TomlTable::read(std::string_view key, std::vector<double>& value, double min, double max) {
  const toml::node* node = find(key);
  if (!node) return;
  const toml::array* arr = node->as_array();
  if (!arr) fail(key, "expected an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *arr) {
    if (!e.is_number()) fail(key, "expected an array of numbers");
    const double v = *e.value<double>();
    if (!std::isfinite(v) || v < min || v > max)
      fail(key, fmt::format("every value must be within [{}, {}]", min, max));
    out.push_back(v);
  }
  value = std::move(out);
}

void TomlTable::read(std::string_view key, std::vector<std::string>& value) {
  const toml::node* node = find(key);
  if (!node) return;
  const toml::array* arr = node->as_array();
  if (!arr) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *arr) {
    if (!e.is_string()) fail(key, "expected an array of strings");
    out.push_back(*e.value<std::string>());
  }
  value = std::move(out);
}

void TomlTable::require(std::string_view key) const {
  if (!table_.contains(key)) {
    throw InputError(
        fmt::format("{}: missing required key '{}{}'", where(table_.source()), prefix_, key));
  }
}

TomlTable TomlTable::table(std::string_view key) {
  const toml::node* node = find(key);
  if (!node) return TomlTable(kEmpty, source_, prefix_ + std::string(key) + ".");
  if (!node->is_table()) fail(key, "expected a table");
  return TomlTable(*node->as_table(), source_, prefix_ + std::string(key) + ".");
}

std::vector<TomlTable> TomlTable::array_of_tables(std::string_view key) {
  std::vector<TomlTable> out;
  const toml::node* node = find(key);
  if (!node) return out;
  const toml::array* arr = node->as_array();
  if (!arr || !arr->is_array_of_tables()) fail(key, "expected an array of tables [[...]]");
  for (size_t i = 0; i < arr->size(); ++i) {
    out.emplace_back(*arr->get(i)->as_table(), source_,
                     fmt::format("{}{}[{}].", prefix_, key, i + 1));
  }
  return out;
}

void TomlTable::finish() const {
  for (const auto& [k, node] : table_) {
    if (!used_.contains(k.str())) {
      throw InputError(fmt::format("{}: unknown key '{}{}'", where(k.source()), prefix_, k.str()));
    }
  }
}

std::string toml_quoted(std::string_view text) {
  // a basic string: backslash, quote and control characters escaped, the rest as it is
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if ((c >= 0 && c < 0x20) || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<int>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

toml::table parse_toml_text(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: {}", source_name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

toml::table parse_toml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_toml_text(ss.str(), path);
}

}  // namespace iceload
