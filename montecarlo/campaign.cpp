#include "montecarlo/campaign.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "common/error.hpp"

namespace hale::mc {
namespace {
namespace fs = std::filesystem;

std::string node_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

// A map of dotted data paths to values ("scenario.wind.enabled: false").
Overrides read_overrides(const YamlMap& top, const std::string& key) {
  Overrides out;
  if (!top.has(key)) return out;
  const YamlMap m = top.map(key);
  for (const auto& kv : m.node()) {
    const auto path = kv.first.as<std::string>();
    if (kv.second.IsMap() || !kv.second.IsDefined() || kv.second.IsNull())
      throw InputError(m.file(), m.key_path(path), "<map or empty>", "a value",
                       kv.first.Mark().line + 1);
    out.push_back({path, node_text(kv.second)});
  }
  return out;
}

std::uint64_t read_seed(const YamlMap& top) {
  const YAML::Node n = top.node()["master_seed"];
  if (!n.IsDefined() || !n.IsScalar())
    throw InputError(top.file(), "master_seed", "<missing>", "an integer in [0, 2^64)", top.line());
  const std::string& s = n.Scalar();
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw InputError(top.file(), "master_seed", s, "an integer in [0, 2^64)", n.Mark().line + 1);
  return v;
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
  out += ';';
}

}  // namespace

std::string scenario_file_of(const std::string& campaign_file) {
  const YamlMap top(load_yaml_file(campaign_file), campaign_file);
  return top.has("scenario") ? top.file_path("scenario") : std::string();
}

Campaign load_campaign(const std::string& file, const NominalLookup& nominal) {
  return parse_campaign(load_yaml_file(file), file, nominal);
}

Campaign parse_campaign(const YAML::Node& root, const std::string& file,
                        const NominalLookup& nominal) {
  const YamlMap top(root, file);
  top.allow_only({"name", "description", "runs", "master_seed", "scenario", "set", "reference",
                  "dispersions", "deviation"});
  Campaign c;
  c.file = file;
  c.name = top.text("name");
  c.scenario_file = top.has("scenario") ? top.file_path("scenario") : std::string();
  c.runs = top.integer("runs");
  if (c.runs < 1 || c.runs > kMaxRuns)
    top.fail("runs", std::to_string(c.runs), "an integer in [1, " + std::to_string(kMaxRuns) + "]");
  c.master_seed = read_seed(top);
  c.common = read_overrides(top, "set");
  c.reference = read_overrides(top, "reference");

  const YamlList list = top.list("dispersions");
  std::set<std::string> keys;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap entry = list.map(i);
    Dispersion d = parse_dispersion(entry, nominal);
    if (!keys.insert(d.key).second)
      entry.fail("key", d.key, "a key not dispersed twice (an earlier entry has it)");
    for (const auto& o : c.common)
      if (o.path == d.key)
        entry.fail("key", d.key, "a key not also fixed under 'set' (remove one of the two)");
    c.dispersions.push_back(std::move(d));
  }

  if (top.has("deviation")) {
    const YamlMap dev = top.map("deviation");
    dev.allow_only({"channel", "bound", "confidence", "quantiles"});
    c.deviation.channel = dev.text("channel", c.deviation.channel);
    if (dev.has("bound")) {
      c.deviation.bound = dev.positive("bound");
      if (c.deviation.bound > 1e6) dev.fail("bound", dev.text("bound"), "a number in (0, 1e6]");
      c.deviation.has_bound = true;
    }
    c.deviation.confidence = dev.number("confidence", c.deviation.confidence);
    if (!(c.deviation.confidence > 0.0 && c.deviation.confidence < 1.0))
      dev.fail("confidence", std::to_string(c.deviation.confidence), "a number in (0, 1)");
    if (dev.has("quantiles")) {
      c.deviation.quantile_levels = dev.numbers("quantiles");
      for (const double p : c.deviation.quantile_levels)
        if (p < 0.0 || p > 1.0) dev.fail("quantiles", std::to_string(p), "levels in [0, 1]");
    }
  }
  return c;
}

std::string fingerprint(const Campaign& c) {
  std::string canon = "hale-mc-1;" + std::to_string(c.master_seed) + ";" + c.deviation.channel +
                      ";" + c.data_identity + ";";
  for (const auto& o : c.common) canon += "set:" + o.path + "=" + o.value + ";";
  for (const auto& o : c.reference) canon += "ref:" + o.path + "=" + o.value + ";";
  for (const auto& d : c.dispersions) {
    canon += d.key + ":" + std::to_string(static_cast<int>(d.distribution)) + "," +
             std::to_string(static_cast<int>(d.reference)) + ",";
    for (const double v : {d.nominal, d.min, d.max, d.mean, d.sigma, d.value})
      append_number(canon, v);
    for (const double v : d.values) append_number(canon, v);
    for (const double v : d.weights) append_number(canon, v);
  }
  for (const auto& f : c.data_files) canon += "file:" + f.path + "=" + f.digest + ";";
  return content_digest(canon);  // FNV-1a 64
}

std::string campaign_folder(const Campaign& c) {
  const fs::path folder = fs::path(c.file).parent_path();
  return folder.empty() ? std::string(".") : folder.string();
}

std::vector<InputFileRead> relative_data_files(const std::vector<InputFileRead>& reads,
                                               const std::string& base_dir) {
  std::error_code ec;
  fs::path base = fs::weakly_canonical(fs::absolute(base_dir.empty() ? "." : base_dir), ec);
  if (ec) base = fs::absolute(base_dir.empty() ? "." : base_dir).lexically_normal();
  std::vector<InputFileRead> out;
  out.reserve(reads.size());
  for (const auto& r : reads) {
    const fs::path path(r.path);
    const fs::path relative = path.is_absolute() ? path.lexically_relative(base) : path;
    out.push_back({relative.empty() ? path.string() : relative.generic_string(), r.digest});
  }
  const auto order = [](const InputFileRead& a, const InputFileRead& b) {
    return a.path != b.path ? a.path < b.path : a.digest < b.digest;
  };
  std::sort(out.begin(), out.end(), order);
  out.erase(std::unique(out.begin(), out.end(),
                        [](const InputFileRead& a, const InputFileRead& b) {
                          return a.path == b.path && a.digest == b.digest;
                        }),
            out.end());
  return out;
}

std::vector<std::string> data_file_changes(const std::vector<InputFileRead>& before,
                                           const std::vector<InputFileRead>& now,
                                           const std::string& base_dir, const std::string& what) {
  // A path read twice with different bytes (changed while being read) keeps every digest.
  std::map<std::string, std::vector<std::string>> old_digests, new_digests;
  for (const auto& f : before) old_digests[f.path].push_back(f.digest);
  for (const auto& f : now) new_digests[f.path].push_back(f.digest);
  const auto shown = [&base_dir](const std::string& path) {
    const fs::path p(path);
    return (p.is_absolute() ? p : (fs::path(base_dir) / p)).lexically_normal().string();
  };
  const auto join = [](const std::vector<std::string>& digests) {
    std::string out;
    for (const auto& d : digests) out += (out.empty() ? "" : "/") + d;
    return out;
  };
  std::vector<std::string> out;
  for (const auto& [path, digests] : new_digests) {
    const auto it = old_digests.find(path);
    if (it == old_digests.end()) {
      out.push_back(shown(path) + " is read now but was not when " + what + " was started");
    } else if (it->second != digests) {
      out.push_back(shown(path) + " changed since " + what + " was started (digest " +
                    join(it->second) + ", now " + join(digests) + ")");
    }
  }
  for (const auto& [path, digests] : old_digests)
    if (new_digests.find(path) == new_digests.end())
      out.push_back(shown(path) + " was read when " + what + " was started but is not now");
  return out;
}

nlohmann::ordered_json data_files_json(const std::vector<InputFileRead>& files) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& f : files) list.push_back({{"path", f.path}, {"digest", f.digest}});
  return list;
}

std::vector<InputFileRead> data_files_from_json(const nlohmann::json& list,
                                                const std::string& file) {
  if (!list.is_array())
    throw InputError(file, "data_files", list.dump().substr(0, 40), "a list of data files");
  std::vector<InputFileRead> out;
  for (const auto& f : list) {
    if (!f.is_object() || !f.contains("path") || !f.contains("digest") || !f["path"].is_string() ||
        !f["digest"].is_string())
      throw InputError(file, "data_files", f.dump().substr(0, 40),
                       "{\"path\": ..., \"digest\": ...}");
    out.push_back({f["path"].get<std::string>(), f["digest"].get<std::string>()});
  }
  return out;
}

}  // namespace hale::mc
