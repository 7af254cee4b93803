// Strict TOML table reading: every key is checked for type and range, and any key left unread
// is reported as unknown. Messages name the file, the line and the dotted key.
#pragma once

#include <toml++/toml.h>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "iceload/estimator/error.hpp"
#include "iceload/estimator/geometry.hpp"

namespace iceload {

class TomlTable {
 public:
  TomlTable(const toml::table& table, std::string source, std::string prefix);

  // Optional keys keep their default when absent.
  void read(std::string_view key, double& value, double min, double max);
  void read(std::string_view key, int& value, int min, int max);
  void read(std::string_view key, bool& value);
  void read(std::string_view key, std::string& value);
  void read(std::string_view key, std::vector<double>& value, double min, double max);
  void read(std::string_view key, std::vector<std::string>& value);
  void read_vec3(std::string_view key, Vec3& value);  // array of three numbers
  bool has(std::string_view key) const { return table_.contains(key); }
  // A required key: error when absent.
  void require(std::string_view key) const;
  // A sub-table, or an empty one when absent.
  TomlTable table(std::string_view key);
  // An array of tables (e.g. [[imu]]).
  std::vector<TomlTable> array_of_tables(std::string_view key);
  // Report keys that were never read. Call after all reads.
  void finish() const;

  const std::string& source() const { return source_; }
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

 private:
  const toml::node* find(std::string_view key);
  std::string where(const toml::source_region& region) const;

  const toml::table& table_;
  std::string source_;
  std::string prefix_;
  std::set<std::string, std::less<>> used_;
  static const toml::table kEmpty;
};

// `text` as a TOML basic string, "..." with backslashes, quotes and control characters escaped
// (for the hand-written TOML of vessel.toml and its kin: a name or path must read back as itself).
std::string toml_quoted(std::string_view text);

// Parse a whole file; syntax errors become InputError with file:line:column.
toml::table parse_toml_file(const std::string& path);
toml::table parse_toml_text(std::string_view text, const std::string& source_name);

}  // namespace iceload
