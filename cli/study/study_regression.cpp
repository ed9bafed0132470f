#include "cli/study/study_regression.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "common/yaml_access.hpp"

namespace hale::study {
namespace {
using nlohmann::json;

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "", "a readable file written by hale study");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path, "", "", std::string("JSON (") + e.what() + ")");
  }
}

// The value at a '/'-separated path of a study document; a missing value is an InputError.
double number_at(const StudyDocument& d, const std::string& pointer) {
  const json::json_pointer p(pointer);
  if (!d.study.contains(p) || !d.study.at(p).is_number())
    throw InputError(d.dir + "/study.json", pointer, "",
                     "a number (the studies must have the same steps)");
  return d.study.at(p).get<double>();
}

// As number_at; null (not reached within the sweep) reads as +infinity.
double number_or_infinity(const StudyDocument& d, const std::string& pointer) {
  const json::json_pointer p(pointer);
  if (d.study.contains(p) && d.study.at(p).is_null())
    return std::numeric_limits<double>::infinity();
  return number_at(d, pointer);
}

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

class Comparer {
 public:
  Comparer(const StudyDocument& base, const StudyDocument& run, const StudyTolerances& tol)
      : base_(base), run_(run), tol_(tol) {}

  void add(const std::string& quantity, double b, double r, double allowed, Direction direction) {
    StudyComparison c{quantity, b, r, allowed, direction, true, "ok"};
    const double change = r - b;
    if (std::abs(change) > allowed) {
      if (direction == Direction::kNone) {
        // No direction (a signed deviation): any change fails; with worse_only, a change
        // fails when the magnitude grows.
        c.verdict = "changed";
        c.passed = tol_.worse_only && std::abs(r) <= std::abs(b) + allowed;
      } else {
        const bool worse = direction == Direction::kHigherIsWorse ? change > 0 : change < 0;
        c.verdict = worse ? "worse" : "better";
        c.passed = !worse && tol_.worse_only;
      }
    }
    out_.push_back(c);
  }
  void add_at(const std::string& quantity, const std::string& pointer, double allowed_abs,
              double allowed_rel, Direction direction) {
    const double b = number_at(base_, pointer), r = number_at(run_, pointer);
    add(quantity, b, r, std::max(allowed_abs, allowed_rel * std::abs(b)), direction);
  }
  void add_count(const std::string& quantity, double b, double r) {
    add(quantity, b, r, tol_.failures, Direction::kHigherIsWorse);
  }
  std::vector<StudyComparison> take() { return std::move(out_); }

 private:
  const StudyDocument& base_;
  const StudyDocument& run_;
  const StudyTolerances& tol_;
  std::vector<StudyComparison> out_;
};

// The values of `key` in the records of a list, for matching the same sweep point or horizon.
std::vector<double> keys_of(const StudyDocument& d, const std::string& pointer,
                            const std::string& key) {
  const json::json_pointer p(pointer);
  if (!d.study.contains(p) || !d.study.at(p).is_array())
    throw InputError(d.dir + "/study.json", pointer, "",
                     "a list (the studies must have the same steps)");
  std::vector<double> keys;
  for (const json& r : d.study.at(p)) keys.push_back(r.at(key).get<double>());
  return keys;
}

void compare_list(Comparer& c, const StudyDocument& base, const StudyDocument& run,
                  const std::string& pointer, const std::string& key, const std::string& label,
                  const std::string& unit, const StudyTolerances& tol) {
  const auto kb = keys_of(base, pointer, key), kr = keys_of(run, pointer, key);
  // The same grid point: equal to 1e-12 (relative), as a grid computed as start + k step is
  // equal only to the rounding of the arithmetic that computed it.
  const auto same_point = [](double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max({std::abs(a), std::abs(b), 1.0});
  };
  if (kb.size() != kr.size() || !std::equal(kb.begin(), kb.end(), kr.begin(), same_point)) {
    std::string expected = "the same " + key;
    expected += " values as the baseline " + base.dir + " (the studies are not comparable)";
    throw InputError(run.dir + "/study.json", pointer, "", expected);
  }
  for (std::size_t i = 0; i < kb.size(); ++i) {
    const std::string at = pointer + "/" + std::to_string(i);
    const bool fb = base.study.at(json::json_pointer(at + "/feasible")).get<bool>();
    const bool fr = run.study.at(json::json_pointer(at + "/feasible")).get<bool>();
    std::string name = "bound at " + label;
    name += " = " + format(kb[i]);
    name += unit + " (m)";
    if (fb && fr) {
      c.add_at(name, at + "/bound_m", 0.0, tol.bound_relative, Direction::kHigherIsWorse);
    } else if (fb != fr) {  // feasibility lost is worse; gained is better
      c.add(name + ", feasible", fb ? 1.0 : 0.0, fr ? 1.0 : 0.0, 0.0, Direction::kLowerIsWorse);
    }
  }
}

}  // namespace

StudyTolerances load_study_tolerances(const std::string& file) {
  StudyTolerances t;
  const YamlMap top(load_yaml_file(file), file);
  top.allow_only({"study"});
  const YamlMap m = top.map("study");
  m.allow_only({"bound_relative", "b_absolute", "deviation_m", "deviation_relative", "failures",
                "worse_only"});
  t.bound_relative = m.number_in("bound_relative", 0.0, 1.0, t.bound_relative);
  t.b_absolute = m.number_in("b_absolute", 0.0, 1.0, t.b_absolute);
  t.deviation_m = m.number_in("deviation_m", 0.0, 1e3, t.deviation_m);
  t.deviation_relative = m.number_in("deviation_relative", 0.0, 1.0, t.deviation_relative);
  t.failures = m.integer("failures", t.failures);
  if (t.failures < 0) m.fail("failures", std::to_string(t.failures), "an integer >= 0");
  t.worse_only = m.flag("worse_only", t.worse_only);
  return t;
}

bool is_study_dir(const std::string& dir) {
  return std::filesystem::exists(std::filesystem::path(dir) / "study.json");
}

StudyDocument load_study_document(const std::string& dir) {
  StudyDocument d{dir, read_json_file(dir + "/study.json"), read_json_file(dir + "/claims.json")};
  if (d.study.value("state", std::string()) != "finished") {
    throw InputError(dir + "/study.json", "state", d.study.value("state", std::string()),
                     "finished (continue the study with hale study --resume)");
  }
  return d;
}

std::vector<StudyComparison> compare_studies(const StudyDocument& base, const StudyDocument& run,
                                             const StudyTolerances& tol) {
  Comparer c(base, run, tol);
  const std::string bounds = "/steps/3-bounds";
  const double design_b = number_at(base, bounds + "/design/b");
  c.add_at("design b", bounds + "/design/b", 0.0, 0.0, Direction::kNone);
  c.add_at("bound at the design b = " + format(design_b) + " (m)", bounds + "/design/bound_m", 0.0,
           tol.bound_relative, Direction::kHigherIsWorse);
  // The covered bound (the derivative factors too), when the baseline has one.
  if (base.study.contains(json::json_pointer(bounds + "/design_covered/bound_m")))
    c.add_at("covered bound at the design b (m)", bounds + "/design_covered/bound_m", 0.0,
             tol.bound_relative, Direction::kHigherIsWorse);
  c.add_at("largest feasible b", bounds + "/largest_feasible_b", tol.b_absolute, 0.0,
           Direction::kLowerIsWorse);
  // Not reached within the sweep: +infinity, so that reaching it is worse and both not is ok.
  const double ib = number_or_infinity(base, bounds + "/impact_b");
  const double ir = number_or_infinity(run, bounds + "/impact_b");
  c.add("impact b (inf: not reached within the sweep)", ib, ir,
        std::isinf(ib) && std::isinf(ir) ? 0.0 : tol.b_absolute, Direction::kLowerIsWorse);
  compare_list(c, base, run, bounds + "/sweep", "b", "b", "", tol);
  compare_list(c, base, run, "/steps/4-horizons/records", "horizon_s", "T - t0", " s", tol);
  const std::string cover = "/steps/4-horizons/cover";
  if (base.study.contains(json::json_pointer(cover + "/records"))) {
    compare_list(c, base, run, cover + "/records", "horizon_s", "T - t0", " s, covered", tol);
    c.add_at("trajectory term, largest (m)", cover + "/term/max_m", tol.deviation_m,
             tol.deviation_relative, Direction::kHigherIsWorse);
  }

  const std::string wc = "/steps/5-worst-case";
  c.add_at("worst-case bound at the replay b (m)", wc + "/bound_m", 0.0, tol.bound_relative,
           Direction::kHigherIsWorse);
  const auto replay = [&](const StudyDocument& d) {
    double worst = 0.0;
    for (const json& r : d.study.at(json::json_pointer(wc + "/replays")))
      worst = std::max(worst, std::abs(r.at("deviation_m").get<double>()));
    return worst;
  };
  const double rb = replay(base);
  c.add("worst-case replay, largest |dh(T)| (m)", rb, replay(run),
        std::max(tol.deviation_m, tol.deviation_relative * rb), Direction::kHigherIsWorse);

  const std::string dev = "/steps/6-montecarlo/summary/deviation";
  const json& qb = base.study.at(json::json_pointer(dev + "/end/quantiles"));
  for (const auto& [p, v] : qb.items()) {
    std::string name = "Monte-Carlo dh(t_end) quantile " + p;
    name += " (m)";
    std::string pointer = dev + "/end/quantiles/";
    pointer += p;
    c.add_at(name, pointer, tol.deviation_m, tol.deviation_relative, Direction::kNone);
  }
  c.add_at("Monte-Carlo largest |dh(t)| (m)", dev + "/max_abs/max", tol.deviation_m,
           tol.deviation_relative, Direction::kHigherIsWorse);
  const std::string mc = "/steps/6-montecarlo/summary";
  c.add_count("Monte-Carlo failed runs", number_at(base, mc + "/failures/count"),
              number_at(run, mc + "/failures/count"));
  if (base.study.contains(json::json_pointer(dev + "/bound/end_beyond/count"))) {
    c.add_at("Monte-Carlo runs with |dh(t_end)| beyond the bound", dev + "/bound/end_beyond/count",
             tol.failures, 0.0, Direction::kHigherIsWorse);
  }

  // A claim that held in the baseline and fails now is a regression whatever the tolerances.
  for (const json& cb : base.claims) {
    const std::string name = cb.at("name").get<std::string>();
    const auto it = std::find_if(run.claims.begin(), run.claims.end(),
                                 [&](const json& cr) { return cr.at("name") == name; });
    if (it == run.claims.end())
      throw InputError(run.dir + "/claims.json", name, "", "the claims of the baseline");
    c.add("claim " + name + " holds", cb.at("holds").get<bool>() ? 1 : 0,
          it->at("holds").get<bool>() ? 1 : 0, 0.0, Direction::kLowerIsWorse);
  }
  auto out = c.take();
  for (auto& r : out)
    if (r.quantity.rfind("claim ", 0) == 0 && r.verdict == "worse") r.verdict = "claim lost";
  return out;
}

}  // namespace hale::study
