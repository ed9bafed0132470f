#include "common/dispersion.hpp"

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.hpp"

namespace hale {
namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// Keys each distribution reads; any other parameter key is a mistake worth reporting.
std::vector<std::string_view> parameters_of(Distribution d) {
  switch (d) {
    case Distribution::kUniform:
      return {"min", "max"};
    case Distribution::kNormal:
      return {"mean", "sigma"};
    case Distribution::kTruncatedNormal:
      return {"mean", "sigma", "min", "max"};
    case Distribution::kFixed:
      return {"value"};
    case Distribution::kDiscrete:
      return {"values", "weights"};
  }
  return {};
}

void reject_unused_parameters(const YamlMap& e, Distribution d, const std::string& name) {
  const auto used = parameters_of(d);
  for (const std::string_view k : {"min", "max", "mean", "sigma", "value", "values", "weights"}) {
    if (!e.has(std::string(k))) continue;
    if (std::find(used.begin(), used.end(), k) == used.end())
      e.fail(std::string(k), "<given>", "no '" + std::string(k) + "' for distribution " + name);
  }
}

Distribution distribution_of(const std::string& word) {
  if (word == "uniform") return Distribution::kUniform;
  if (word == "normal") return Distribution::kNormal;
  if (word == "truncated_normal") return Distribution::kTruncatedNormal;
  if (word == "fixed") return Distribution::kFixed;
  return Distribution::kDiscrete;
}

Reference reference_of(const std::string& word) {
  if (word == "offset") return Reference::kOffset;
  if (word == "relative") return Reference::kRelative;
  return Reference::kAbsolute;
}

double lookup_nominal(const YamlMap& e, const std::string& key, const NominalLookup& nominal) {
  try {
    return nominal(key);
  } catch (const InputError& err) {
    e.fail("key", key, std::string("a numeric value in the data (") + err.what() + ")");
  }
}

// Truncated standard normal on [a, b] by inversion of one uniform draw. Works in the lower tail,
// mirroring an interval that lies in the upper tail, so Phi(b) - Phi(a) never cancels.
double truncated_standard_normal(double a, double b, double u) {
  if (a > 0.0) return -truncated_standard_normal(-b, -a, 1.0 - u);
  const double pa = normal_cdf(a);
  const double pb = normal_cdf(b);
  const double p = pa + u * (pb - pa);
  if (!(p > 0.0)) return a;
  if (!(p < 1.0)) return b;
  return std::clamp(normal_quantile(p), a, b);
}

}  // namespace

double normal_cdf(double z) {
  return boost::math::cdf(boost::math::normal_distribution<double>(0.0, 1.0), z);
}

double normal_quantile(double p) {
  return boost::math::quantile(boost::math::normal_distribution<double>(0.0, 1.0), p);
}

double Dispersion::to_value(double x) const {
  switch (reference) {
    case Reference::kAbsolute:
      return x;
    case Reference::kOffset:
      return nominal + x;
    case Reference::kRelative:
      return nominal * (1.0 + x);
  }
  return x;
}

std::pair<double, double> value_range(const Dispersion& d) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (d.distribution) {
    case Distribution::kUniform:
    case Distribution::kTruncatedNormal:
      return {std::min(d.to_value(d.min), d.to_value(d.max)),
              std::max(d.to_value(d.min), d.to_value(d.max))};
    case Distribution::kNormal:
      return {-kInf, kInf};
    case Distribution::kFixed:
      return {d.to_value(d.value), d.to_value(d.value)};
    case Distribution::kDiscrete: {
      double lo = kInf;
      double hi = -kInf;
      for (const double v : d.values) {
        lo = std::min(lo, d.to_value(v));
        hi = std::max(hi, d.to_value(v));
      }
      return {lo, hi};
    }
  }
  throw LogicError("unknown distribution");
}

std::pair<double, double> bounded_value_range(const Dispersion& d, const std::string& purpose) {
  if (d.distribution == Distribution::kNormal)
    throw InputError(d.file, d.entry.empty() ? "distribution" : d.entry + ".distribution", "normal",
                     "a bounded distribution (uniform, truncated_normal, fixed, discrete) for " +
                         d.key + ": " + purpose + " needs the range of its values");
  return value_range(d);
}

Dispersion parse_dispersion(const YamlMap& e, const NominalLookup& nominal) {
  e.allow_only({"key", "distribution", "reference", "min", "max", "mean", "sigma", "value",
                "values", "weights"});
  Dispersion d;
  d.file = e.file();
  d.entry = e.path();
  d.key = e.text("key");
  const bool known_document = d.key.rfind("aircraft.", 0) == 0 || d.key.rfind("fcs.", 0) == 0 ||
                              d.key.rfind("scenario.", 0) == 0;
  if (!known_document)
    e.fail("key", d.key, "a data path starting with aircraft., fcs. or scenario.");
  d.nominal = lookup_nominal(e, d.key, nominal);

  const std::string name =
      e.choice("distribution", {"uniform", "normal", "truncated_normal", "fixed", "discrete"});
  d.distribution = distribution_of(name);
  d.reference = reference_of(e.choice("reference", {"absolute", "offset", "relative"}, "absolute"));
  reject_unused_parameters(e, d.distribution, name);
  if (d.reference == Reference::kRelative && d.nominal == 0.0)
    e.fail("reference", "relative", "a nonzero nominal value of " + d.key + " (it is 0)");

  const bool has_bounds =
      d.distribution == Distribution::kUniform || d.distribution == Distribution::kTruncatedNormal;
  if (has_bounds) {
    d.min = e.number("min");
    d.max = e.number("max");
    if (!(d.min < d.max))
      e.fail("max", number_text(d.max), "a number > min = " + number_text(d.min));
  }
  if (d.distribution == Distribution::kNormal || d.distribution == Distribution::kTruncatedNormal) {
    // Offsets and fractions are centred on the nominal unless told otherwise; values are not.
    d.mean = d.reference == Reference::kAbsolute ? e.number("mean") : e.number("mean", 0.0);
    d.sigma = e.number("sigma");
    if (!(d.sigma > 0.0))
      e.fail("sigma", number_text(d.sigma),
             "a number > 0 (use distribution: fixed for a constant)");
  }
  if (d.distribution == Distribution::kTruncatedNormal && (d.mean < d.min || d.mean > d.max))
    e.fail("mean", number_text(d.mean),
           "a mean in [min, max] = [" + number_text(d.min) + ", " + number_text(d.max) + "]");
  if (d.distribution == Distribution::kFixed) d.value = e.number("value");
  if (d.distribution == Distribution::kDiscrete) {
    d.values = e.numbers("values");
    if (d.values.empty()) e.fail("values", "[]", "at least one value");
    if (e.has("weights")) {
      d.weights = e.numbers("weights");
      if (d.weights.size() != d.values.size())
        e.fail("weights", std::to_string(d.weights.size()) + " weights",
               std::to_string(d.values.size()) + " weights, one per value");
    } else {
      d.weights.assign(d.values.size(), 1.0);
    }
    double total = 0.0;
    for (const double w : d.weights) {
      if (!(w >= 0.0)) e.fail("weights", number_text(w), "weights >= 0");
      total += w;
    }
    if (!(total > 0.0)) e.fail("weights", "all zero", "at least one weight > 0");
    for (double& w : d.weights) w /= total;
  }

  if (has_bounds) {
    const auto [lo, hi] = value_range(d);
    if (d.nominal < lo || d.nominal > hi)
      e.fail("min", number_text(d.min),
             "bounds whose values [" + number_text(lo) + ", " + number_text(hi) +
                 "] contain the nominal " + number_text(d.nominal) + " of " + d.key);
  }
  return d;
}

double sample(const Dispersion& d, RandomEngine& engine) {
  switch (d.distribution) {
    case Distribution::kUniform:
      return d.to_value(d.min + (d.max - d.min) * uniform01(engine));
    case Distribution::kNormal:
      return d.to_value(d.mean + d.sigma * standard_normal(engine));
    case Distribution::kTruncatedNormal: {
      const double a = (d.min - d.mean) / d.sigma;
      const double b = (d.max - d.mean) / d.sigma;
      const double x = d.mean + d.sigma * truncated_standard_normal(a, b, uniform01(engine));
      return d.to_value(std::clamp(x, d.min, d.max));
    }
    case Distribution::kFixed:
      return d.to_value(d.value);
    case Distribution::kDiscrete: {
      const double u = uniform01(engine);
      double cumulative = 0.0;
      for (std::size_t i = 0; i + 1 < d.values.size(); ++i) {
        cumulative += d.weights[i];
        if (u < cumulative) return d.to_value(d.values[i]);
      }
      return d.to_value(d.values.back());
    }
  }
  return d.nominal;
}

}  // namespace hale
