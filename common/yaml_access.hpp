#pragma once
// Path-aware, typed access to YAML files. Every failure names the file, the key path, the line,
// the value found and what was expected. Data values can be overridden by dotted path
// ("mass.mass_kg=140", list elements by index: "wing.stations.3.chord_m=1.1").
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hale {

// Loads a YAML file; an unreadable file or a syntax error is an InputError with the line.
YAML::Node load_yaml_file(const std::string& path);

// One override "key.path=value"; the value is parsed as YAML (number, string, list).
struct Override {
  std::string path;
  std::string value;
};
using Overrides = std::vector<Override>;

// Parses "key.path=value"; a string without '=' or with an empty path is an InputError.
Override parse_override(const std::string& text);

// The overrides whose path starts with "prefix.", with the prefix removed.
Overrides overrides_with_prefix(const Overrides& all, std::string_view prefix);

// Replaces the value at an existing path; an unknown path is an InputError (overrides never create
// keys, so a typo cannot pass silently).
void apply_override(YAML::Node root, const Override& item, const std::string& file);
void apply_overrides(YAML::Node root, const Overrides& items, const std::string& file);
// The same, except that an override under one of `optional_sections` (top-level keys whose
// contents have documented defaults, e.g. "optimizer") may create the keys it names: the caller's
// reader must check every key of those sections (YamlMap::allow_only), so that a typo is still an
// InputError naming it.
void apply_overrides(YAML::Node root, const Overrides& items, const std::string& file,
                     const std::vector<std::string>& optional_sections);

// Reads the scalar at an existing dotted path (for "relative to nominal" dispersions).
double number_at_path(const YAML::Node& root, const std::string& path, const std::string& file);

class YamlList;

// No value of this toolkit's documents (SI units) reaches this magnitude: a number beyond it is
// a typo or an overflow, reported at its own key rather than as a failure of what it feeds.
inline constexpr double kMaxInputMagnitude = 1e12;

// A mapping node with its file and key path.
class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string path = "");

  [[nodiscard]] bool has(const std::string& key) const;
  // Every number read is finite and of magnitude at most kMaxInputMagnitude.
  [[nodiscard]] double number(const std::string& key) const;
  [[nodiscard]] double number(const std::string& key, double fallback) const;
  // Required number in [lo, hi]; `expected` describes the range for the message.
  [[nodiscard]] double number_in(const std::string& key, double lo, double hi) const;
  [[nodiscard]] double number_in(const std::string& key, double lo, double hi,
                                 double fallback) const;
  [[nodiscard]] double positive(const std::string& key) const;
  [[nodiscard]] double positive(const std::string& key, double fallback) const;
  // A number in (0, hi]: the message states the range (and "> 0").
  [[nodiscard]] double positive_at_most(const std::string& key, double hi) const;
  [[nodiscard]] double positive_at_most(const std::string& key, double hi, double fallback) const;
  [[nodiscard]] int integer(const std::string& key) const;
  [[nodiscard]] int integer(const std::string& key, int fallback) const;
  // An integer in [lo, hi].
  [[nodiscard]] int integer_in(const std::string& key, int lo, int hi) const;
  [[nodiscard]] int integer_in(const std::string& key, int lo, int hi, int fallback) const;
  [[nodiscard]] bool flag(const std::string& key) const;
  [[nodiscard]] bool flag(const std::string& key, bool fallback) const;
  [[nodiscard]] std::string text(const std::string& key) const;
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const;
  // One of the given words.
  [[nodiscard]] std::string choice(const std::string& key,
                                   std::initializer_list<std::string_view> allowed) const;
  [[nodiscard]] std::string choice(const std::string& key,
                                   std::initializer_list<std::string_view> allowed,
                                   const std::string& fallback) const;
  [[nodiscard]] std::vector<double> numbers(const std::string& key) const;
  [[nodiscard]] YamlMap map(const std::string& key) const;
  [[nodiscard]] YamlList list(const std::string& key) const;
  // A path relative to this file's folder (for CSV tables referenced from YAML).
  [[nodiscard]] std::string file_path(const std::string& key) const;

  // Every key present must be one of these: catches misspelled keys.
  void allow_only(std::initializer_list<std::string_view> keys) const;

  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& expected) const;

  [[nodiscard]] std::string key_path(const std::string& key) const;
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int line() const;
  [[nodiscard]] const YAML::Node& node() const { return node_; }

 private:
  [[nodiscard]] YAML::Node required(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// A sequence node with its file and key path.
class YamlList {
 public:
  YamlList(YAML::Node node, std::string file, std::string path);
  [[nodiscard]] std::size_t size() const { return node_.size(); }
  [[nodiscard]] YamlMap map(std::size_t i) const;
  [[nodiscard]] double number(std::size_t i) const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// While alive, collects every key path asked for through a YamlMap on the constructing thread, as
// "file|key.path". A key that a loader accepts but never reads is a key whose value is silently
// ignored; the tests load the shipped documents under a recorder and require every key read.
class KeyReadRecorder {
 public:
  KeyReadRecorder();
  ~KeyReadRecorder();
  KeyReadRecorder(const KeyReadRecorder&) = delete;
  KeyReadRecorder& operator=(const KeyReadRecorder&) = delete;
  [[nodiscard]] const std::vector<std::string>& reads() const { return reads_; }
  void add(std::string read) { reads_.push_back(std::move(read)); }

 private:
  std::vector<std::string> reads_;
};

// The folder of a file path, with a trailing '/', or "" for a bare name.
std::string folder_of(const std::string& file);

}  // namespace hale
