#include "common/yaml_access.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/input_file.hpp"

namespace hale {
namespace {

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "<missing>";
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "<list>";
  return "<map>";
}

std::string describe_limit() {
  std::ostringstream e;
  e << kMaxInputMagnitude;
  return e.str();
}

std::string magnitude_limit() { return "a number of magnitude at most " + describe_limit(); }

thread_local std::vector<KeyReadRecorder*> active_key_recorders;

void note_key_read(const std::string& file, const std::string& key_path) {
  for (KeyReadRecorder* r : active_key_recorders) r->add(file + "|" + key_path);
}

int line_of(const YAML::Node& n) { return n.IsDefined() ? n.Mark().line + 1 : -1; }

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// Walks an existing path; returns an undefined node if any step is missing.
YAML::Node walk(YAML::Node root, const std::string& path, const std::string& file) {
  YAML::Node cur = root;
  std::string walked;
  for (const auto& part : split_path(path)) {
    walked += (walked.empty() ? "" : ".") + part;
    if (cur.IsSequence() && is_index(part)) {
      const auto i = std::stoul(part);
      if (i >= cur.size())
        throw InputError(file, walked, part, "an index below " + std::to_string(cur.size()));
      cur.reset(cur[i]);
    } else if (cur.IsMap()) {
      YAML::Node next = cur[part];
      if (!next.IsDefined()) throw InputError(file, walked, "", "an existing key");
      cur.reset(next);
    } else {
      throw InputError(file, walked, "", "an existing key (parent is not a map or list)");
    }
  }
  return cur;
}

// yaml-cpp keeps every pair of a mapping and answers a lookup with the first, so a repeated key
// would pass silently; a key that is itself a list or map ("? [a, b]: 1") is never looked up.
void check_keys(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_keys(node[i], file, path + (path.empty() ? "" : ".") + std::to_string(i));
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw InputError(file, path.empty() ? "<top level>" : path, describe(kv.first),
                       "plain keys (a key that is a list or map is not allowed)",
                       line_of(kv.first));
    const std::string key = kv.first.Scalar();
    const std::string key_path = path.empty() ? key : path + "." + key;
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw InputError(file, key_path, "a second '" + key + "'", "each key once in a map",
                       line_of(kv.first));
    seen.push_back(key);
    check_keys(kv.second, file, key_path);
  }
}

}  // namespace

YAML::Node load_yaml_file(const std::string& path) {
  const std::string text = read_input_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": YAML error: " + e.msg);
  }
  check_keys(root, path, "");
  return root;
}

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set", "", text, "key.path=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Overrides overrides_with_prefix(const Overrides& all, std::string_view prefix) {
  Overrides out;
  const std::string p = std::string(prefix) + ".";
  for (const auto& o : all)
    if (o.path.rfind(p, 0) == 0) out.push_back({o.path.substr(p.size()), o.value});
  return out;
}

void apply_override(YAML::Node root, const Override& item, const std::string& file) {
  YAML::Node target = walk(root, item.path, file);
  YAML::Node value;
  try {
    value = YAML::Load(item.value);
  } catch (const YAML::ParserException&) {
    throw InputError(file, item.path, item.value, "a YAML value");
  }
  // A value replaces one of the same kind: a scalar a scalar, a list a list, a map a map.
  if ((target.IsMap() && !value.IsMap()) || (target.IsSequence() && !value.IsSequence()) ||
      (target.IsScalar() && !value.IsScalar()))
    throw InputError(file, item.path, item.value,
                     target.IsMap()
                         ? "a map value ({key: value, ...})"
                         : (target.IsSequence() ? "a list value ([a, b, ...])" : "a scalar value"));
  // Assigning through a reset node replaces the value inside the tree.
  target = value;
}

void apply_overrides(YAML::Node root, const Overrides& items, const std::string& file) {
  for (const auto& o : items) apply_override(root, o, file);
}

void apply_overrides(YAML::Node root, const Overrides& items, const std::string& file,
                     const std::vector<std::string>& optional_sections) {
  for (const auto& o : items) {
    const std::vector<std::string> parts = split_path(o.path);
    const bool optional =
        !parts.empty() && std::find(optional_sections.begin(), optional_sections.end(),
                                    parts.front()) != optional_sections.end();
    // The first missing key of the path, in maps only (list indices are never created).
    YAML::Node cur = root;
    std::size_t k = 0;
    for (; optional && k < parts.size() && cur.IsMap() && cur[parts[k]].IsDefined(); ++k)
      cur.reset(cur[parts[k]]);
    if (!optional || k == parts.size() || !cur.IsMap()) {
      apply_override(root, o, file);  // every key exists, or the usual error
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::ParserException&) {
      throw InputError(file, o.path, o.value, "a YAML value");
    }
    for (std::size_t j = parts.size() - 1; j > k; --j) {
      YAML::Node wrap(YAML::NodeType::Map);
      wrap[parts[j]] = value;
      value = wrap;
    }
    cur[parts[k]] = value;
  }
}

double number_at_path(const YAML::Node& root, const std::string& path, const std::string& file) {
  const YAML::Node n = walk(YAML::Clone(root), path, file);
  try {
    if (n.IsScalar()) {
      const double v = n.as<double>();
      if (std::isfinite(v) && std::abs(v) <= kMaxInputMagnitude) return v;
    }
  } catch (const YAML::Exception&) {
  }
  throw InputError(file, path, describe(n),
                   "a finite number of magnitude at most " + describe_limit(), line_of(n));
}

std::string folder_of(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

// ---- YamlMap ----------------------------------------------------------------------------------

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap())
    throw InputError(file_, path_.empty() ? "<top level>" : path_, describe(node_), "a map",
                     line_of(node_));
}

std::string YamlMap::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int YamlMap::line() const { return line_of(node_); }

void YamlMap::fail(const std::string& key, const std::string& value,
                   const std::string& expected) const {
  const YAML::Node n = node_[key];
  throw InputError(file_, key_path(key), value, expected, n.IsDefined() ? line_of(n) : line());
}

bool YamlMap::has(const std::string& key) const {
  if (!active_key_recorders.empty()) note_key_read(file_, key_path(key));
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlMap::required(const std::string& key) const {
  if (!has(key)) throw InputError(file_, key_path(key), "<missing>", "a value", line());
  return node_[key];
}

double YamlMap::number(const std::string& key) const {
  const YAML::Node n = required(key);
  double v = 0.0;
  try {
    if (!n.IsScalar()) fail(key, describe(n), "a number");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, describe(n), "a number");
  }
  if (!std::isfinite(v)) fail(key, describe(n), "a finite number");
  if (std::abs(v) > kMaxInputMagnitude) fail(key, describe(n), magnitude_limit());
  return v;
}

double YamlMap::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

double YamlMap::number_in(const std::string& key, double lo, double hi) const {
  const double v = number(key);
  if (v < lo || v > hi) {
    std::ostringstream e;
    e << "a number in [" << lo << ", " << hi << "]";
    fail(key, describe(node_[key]), e.str());
  }
  return v;
}

double YamlMap::number_in(const std::string& key, double lo, double hi, double fallback) const {
  return has(key) ? number_in(key, lo, hi) : fallback;
}

double YamlMap::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0.0)) fail(key, describe(node_[key]), "a number > 0");
  return v;
}

double YamlMap::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

double YamlMap::positive_at_most(const std::string& key, double hi) const {
  const double v = number(key);
  if (!(v > 0.0 && v <= hi)) {
    std::ostringstream e;
    e << "a number in (0, " << hi << "] (> 0 and at most " << hi << ")";
    fail(key, describe(node_[key]), e.str());
  }
  return v;
}

double YamlMap::positive_at_most(const std::string& key, double hi, double fallback) const {
  return has(key) ? positive_at_most(key, hi) : fallback;
}

int YamlMap::integer_in(const std::string& key, int lo, int hi) const {
  const int v = integer(key);
  if (v < lo || v > hi)
    fail(key, std::to_string(v),
         "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

int YamlMap::integer_in(const std::string& key, int lo, int hi, int fallback) const {
  return has(key) ? integer_in(key, lo, hi) : fallback;
}

int YamlMap::integer(const std::string& key) const {
  const YAML::Node n = required(key);
  try {
    if (n.IsScalar()) return n.as<int>();
  } catch (const YAML::Exception&) {
  }
  fail(key, describe(n), "an integer");
}

int YamlMap::integer(const std::string& key, int fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool YamlMap::flag(const std::string& key) const {
  const YAML::Node n = required(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, describe(n), "true or false");
}

bool YamlMap::flag(const std::string& key, bool fallback) const {
  return has(key) ? flag(key) : fallback;
}

std::string YamlMap::text(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsScalar()) fail(key, describe(n), "a string");
  return n.Scalar();
}

std::string YamlMap::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string YamlMap::choice(const std::string& key,
                            std::initializer_list<std::string_view> allowed) const {
  const std::string v = text(key);
  std::string list;
  for (auto a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  fail(key, v, "one of: " + list);
}

std::string YamlMap::choice(const std::string& key, std::initializer_list<std::string_view> allowed,
                            const std::string& fallback) const {
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> YamlMap::numbers(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsSequence()) fail(key, describe(n), "a list of numbers");
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      const double v = n[i].as<double>();
      if (!std::isfinite(v)) throw YAML::Exception(YAML::Mark(), "");
      if (std::abs(v) > kMaxInputMagnitude)
        throw InputError(file_, key_path(key) + "." + std::to_string(i), describe(n[i]),
                         magnitude_limit(), line_of(n[i]));
      out.push_back(v);
    } catch (const YAML::Exception&) {
      throw InputError(file_, key_path(key) + "." + std::to_string(i), describe(n[i]),
                       "a finite number", line_of(n[i]));
    }
  }
  return out;
}

YamlMap YamlMap::map(const std::string& key) const { return {required(key), file_, key_path(key)}; }

YamlList YamlMap::list(const std::string& key) const {
  return {required(key), file_, key_path(key)};
}

std::string YamlMap::file_path(const std::string& key) const {
  const std::string rel = text(key);
  if (!rel.empty() && rel.front() == '/') return rel;
  return folder_of(file_) + rel;
}

void YamlMap::allow_only(std::initializer_list<std::string_view> keys) const {
  for (const auto& kv : node_) {
    const auto k = kv.first.as<std::string>();
    bool ok = false;
    std::string list;
    for (auto a : keys) {
      ok = ok || (k == a);
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!ok)
      throw InputError(file_, key_path(k), "<unknown key>", "one of: " + list, line_of(kv.first));
  }
}

KeyReadRecorder::KeyReadRecorder() { active_key_recorders.push_back(this); }

KeyReadRecorder::~KeyReadRecorder() {
  active_key_recorders.erase(
      std::remove(active_key_recorders.begin(), active_key_recorders.end(), this),
      active_key_recorders.end());
}

// ---- YamlList ---------------------------------------------------------------------------------

YamlList::YamlList(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsSequence())
    throw InputError(file_, path_, describe(node_), "a list", line_of(node_));
}

YamlMap YamlList::map(std::size_t i) const {
  return {node_[i], file_, path_ + "." + std::to_string(i)};
}

double YamlList::number(std::size_t i) const {
  try {
    const double v = node_[i].as<double>();
    if (std::isfinite(v) && std::abs(v) <= kMaxInputMagnitude) return v;
  } catch (const YAML::Exception&) {
  }
  throw InputError(file_, path_ + "." + std::to_string(i), describe(node_[i]),
                   "a finite number of magnitude at most " + describe_limit(), line_of(node_[i]));
}

}  // namespace hale
