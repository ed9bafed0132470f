// Dispersions against the closed forms of their distributions, and the campaign file's errors.
#include "common/dispersion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "common/error.hpp"
#include "montecarlo/campaign.hpp"
#include "montecarlo/sampling.hpp"
#include "tests/montecarlo/synthetic_takeoff.hpp"

namespace hale::mc {
namespace {

constexpr int kSamples = 100000;
// Sample means and variances are checked to 5 standard errors: a false alarm has probability
// about 6e-7 per check, and the seeds are fixed, so a pass is reproducible.
constexpr double kSigmas = 5.0;

Dispersion parse(const std::string& yaml) {
  return parse_dispersion(YamlMap(YAML::Load(yaml), "c.yaml", "dispersions.0"),
                          testing::synthetic_nominal);
}

struct SampleStats {
  double mean = 0.0;
  double var = 0.0;
  double min = 1e300;
  double max = -1e300;
};

SampleStats draw(const Dispersion& d, std::uint64_t seed) {
  RandomEngine engine = make_engine(seed, 0, RandomStream::kSampling);
  std::vector<double> x(kSamples);
  SampleStats s;
  for (auto& v : x) {
    v = sample(d, engine);
    s.mean += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean /= kSamples;
  for (const double v : x) s.var += (v - s.mean) * (v - s.mean);
  s.var /= (kSamples - 1);
  return s;
}

// Tolerance of a sample variance: its standard error is sqrt((mu4 - sigma^4) / n).
double var_tolerance(double mu4, double var) {
  return kSigmas * std::sqrt((mu4 - var * var) / kSamples);
}

double phi(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

TEST(Dispersion, UniformOffsetAroundNominalHasUniformMoments) {
  const auto d = parse(
      "{key: scenario.initial.veas_mps, distribution: uniform, reference: offset, "
      "min: -1, max: 1}");
  const SampleStats s = draw(d, 11);
  const double var = 4.0 / 12.0;  // (b - a)^2 / 12
  EXPECT_NEAR(s.mean, 10.0, kSigmas * std::sqrt(var / kSamples));
  EXPECT_NEAR(s.var, var, var_tolerance(16.0 / 80.0, var));  // mu4 = (b - a)^4 / 80
  EXPECT_GE(s.min, 9.0);
  EXPECT_LE(s.max, 11.0);
  EXPECT_LT(s.min, 9.0 + 1e-3);  // the whole interval is reached
  EXPECT_GT(s.max, 11.0 - 1e-3);
}

TEST(Dispersion, RelativeNormalScalesWithNominal) {
  const auto d = parse(
      "{key: scenario.wind.gust.gradient_m, distribution: normal, "
      "reference: relative, sigma: 0.1}");
  const SampleStats s = draw(d, 12);
  const double sigma = 0.1 * 20.0;
  EXPECT_NEAR(s.mean, 20.0, kSigmas * sigma / std::sqrt(kSamples));
  EXPECT_NEAR(s.var, sigma * sigma, var_tolerance(3.0 * std::pow(sigma, 4), sigma * sigma));
}

TEST(Dispersion, TruncatedNormalAtThreeSigmaMatchesClosedForm) {
  // The paper's C_m derivatives: +-15 % as 3 sigma, truncated there.
  const auto d = parse(
      "{key: aircraft.uncertainty.cm_q_factor, distribution: truncated_normal, "
      "reference: relative, sigma: 0.05, min: -0.15, max: 0.15}");
  const SampleStats s = draw(d, 13);
  // Symmetric truncation at +-c sigma: var = sigma^2 (1 - 2 c phi(c) / Z), Z = 2 Phi(c) - 1.
  const double c = 3.0;
  const double z_mass = std::erf(c / std::sqrt(2.0));
  const double var = 0.05 * 0.05 * (1.0 - 2.0 * c * phi(c) / z_mass);
  EXPECT_NEAR(s.mean, 1.0, kSigmas * std::sqrt(var / kSamples));
  EXPECT_NEAR(s.var, var, var_tolerance(3.0 * var * var, var));  // mu4 <= 3 var^2 here
  EXPECT_GE(s.min, 0.85);
  EXPECT_LE(s.max, 1.15);
  EXPECT_LT(var, 0.05 * 0.05);  // truncation removes variance
}

TEST(Dispersion, OneSidedTruncatedNormalInUpperTailHasTheInverseMillsMean) {
  // Interval [1, 4] sigma above the mean: mean = mu + sigma (phi(a) - phi(b)) / (Phi(b) - Phi(a)).
  const auto d = parse(
      "{key: scenario.wind.gust.start_s, distribution: truncated_normal, "
      "reference: absolute, mean: 8, sigma: 0.5, min: 8, max: 10}");
  const SampleStats s = draw(d, 14);
  const double a = 0.0;
  const double b = 4.0;
  const double z = normal_cdf(b) - normal_cdf(a);
  const double mean = 8.0 + 0.5 * (phi(a) - phi(b)) / z;
  const double var =
      0.25 * (1.0 + (a * phi(a) - b * phi(b)) / z - std::pow((phi(a) - phi(b)) / z, 2));
  EXPECT_NEAR(s.mean, mean, kSigmas * std::sqrt(var / kSamples));
  EXPECT_GE(s.min, 8.0);
  EXPECT_LE(s.max, 10.0);
}

TEST(Dispersion, DiscreteWeightsGiveBinomialFrequencies) {
  const auto d = parse(
      "{key: scenario.wind.gust.gradient_m, distribution: discrete, "
      "values: [5, 20, 35], weights: [1, 2, 1]}");
  RandomEngine engine = make_engine(15, 0, RandomStream::kSampling);
  int count20 = 0;
  int count5 = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double v = sample(d, engine);
    count20 += v == 20.0 ? 1 : 0;
    count5 += v == 5.0 ? 1 : 0;
  }
  EXPECT_NEAR(count20, 0.5 * kSamples, kSigmas * std::sqrt(kSamples * 0.25));
  EXPECT_NEAR(count5, 0.25 * kSamples, kSigmas * std::sqrt(kSamples * 0.25 * 0.75));
}

TEST(Dispersion, FixedIsExact) {
  const auto d = parse("{key: scenario.wind.gust.start_s, distribution: fixed, value: 9.5}");
  RandomEngine engine = make_engine(1, 0, RandomStream::kSampling);
  EXPECT_EQ(sample(d, engine), 9.5);
}

void expect_error(const std::string& yaml, const std::string& needle) {
  try {
    (void)parse(yaml);
    FAIL() << "expected an InputError for " << yaml;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos) << e.what();
  }
}

TEST(Dispersion, BadEntriesNameFileKeyAndExpectation) {
  expect_error(
      "{key: aircraft.uncertainty.cm_q_factor, distribution: normal, reference: relative, "
      "sigma: -0.05}",
      "dispersions.0.sigma");
  expect_error(
      "{key: scenario.initial.veas_mps, distribution: uniform, reference: offset, "
      "min: 1, max: -1}",
      "dispersions.0.max");
  expect_error("{key: scenario.initial.veas_mps, distribution: uniform, min: 11, max: 12}",
               "contain the nominal 10");
  expect_error("{key: scenario.initial.vea_mps, distribution: uniform, min: 9, max: 11}",
               "scenario.initial.vea_mps");
  expect_error("{key: wind.gust.gradient_m, distribution: uniform, min: 5, max: 35}",
               "starting with aircraft., fcs. or scenario.");
  expect_error("{key: scenario.initial.veas_mps, distribution: uniform, min: 9, max: 11, sigma: 1}",
               "no 'sigma' for distribution uniform");
  expect_error("{key: scenario.initial.veas_mps, distribution: gaussian, min: 9, max: 11}",
               "one of: uniform");
  expect_error("{key: scenario.initial.veas_mps, distribution: uniform, min: 9, max: 11, sd: 1}",
               "dispersions.0.sd");
}

const char* kCampaign = R"(
name: t
runs: 50
master_seed: 7
set: {scenario.wind.gust.energy_m3ps2: 1.2}
dispersions:
  - {key: scenario.initial.veas_mps, distribution: uniform, reference: offset, min: -1, max: 1}
  - {key: scenario.wind.gust.gradient_m, distribution: uniform, min: 5, max: 35}
)";

TEST(Campaign, DuplicateOrFixedAndDispersedKeysAreRejected) {
  YAML::Node root = YAML::Load(kCampaign);
  root["dispersions"].push_back(
      YAML::Load("{key: scenario.initial.veas_mps, distribution: uniform, min: 9, max: 11}"));
  EXPECT_THROW((void)parse_campaign(root, "c.yaml", testing::synthetic_nominal), InputError);
  root = YAML::Load(kCampaign);
  root["dispersions"].push_back(
      YAML::Load("{key: scenario.wind.gust.energy_m3ps2, distribution: uniform, min: 1, max: 2}"));
  EXPECT_THROW((void)parse_campaign(root, "c.yaml", testing::synthetic_nominal), InputError);
  root = YAML::Load(kCampaign);
  root["runz"] = 3;
  EXPECT_THROW((void)parse_campaign(root, "c.yaml", testing::synthetic_nominal), InputError);
}

TEST(Sampling, RunSamplesDependOnlyOnSeedAndIndex) {
  Campaign small = parse_campaign(YAML::Load(kCampaign), "c.yaml", testing::synthetic_nominal);
  Campaign large = small;
  large.runs = 5000;
  EXPECT_EQ(sample_values(small, 41), sample_values(large, 41));
  EXPECT_NE(sample_values(small, 41), sample_values(small, 42));
  large.master_seed = 8;
  EXPECT_NE(sample_values(small, 41), sample_values(large, 41));
  // Overrides carry the shortest text that reads back to the same double.
  const auto values = sample_values(small, 41);
  const RunCase c = make_case(small, 41, values);
  ASSERT_EQ(c.overrides.size(), 3u);
  EXPECT_EQ(std::stod(c.overrides[1].value), values[0]);
  EXPECT_EQ(c.sensor_noise_seed, derive_seed(7, 41, RandomStream::kSensorNoise));
  EXPECT_NE(c.sensor_noise_seed, c.turbulence_seed);
}

TEST(Sampling, ShippedTakeoffCampaignMatchesThePaper) {
  const Campaign c = load_campaign(std::string(HALE_SOURCE_DIR) + "/data/campaigns/takeoff.yaml",
                                   testing::synthetic_nominal);
  EXPECT_EQ(c.runs, 1000);
  ASSERT_EQ(c.dispersions.size(), 5u);
  auto [lo, hi] = value_range(c.dispersions[0]);  // V_to +- 1 m/s
  EXPECT_DOUBLE_EQ(lo, 9.0);
  EXPECT_DOUBLE_EQ(hi, 11.0);
  for (int i : {1, 2}) {  // C_m_alpha, C_m_q: +- 15 % at 3 sigma
    std::tie(lo, hi) = value_range(c.dispersions[static_cast<std::size_t>(i)]);
    EXPECT_DOUBLE_EQ(lo, 0.85);
    EXPECT_DOUBLE_EQ(hi, 1.15);
    EXPECT_DOUBLE_EQ(3.0 * c.dispersions[static_cast<std::size_t>(i)].sigma, 0.15);
  }
  std::tie(lo, hi) = value_range(c.dispersions[3]);  // H in [5, 35] m; 2 H_max = V_to * 7 s
  EXPECT_DOUBLE_EQ(lo, 5.0);
  EXPECT_DOUBLE_EQ(hi, 10.0 * 7.0 / 2.0);
  // Both gust directions, equally likely: of 1000 runs, the downdrafts lie within 4 binomial
  // standard deviations (sqrt(1000 / 4) = 15.8) of 500.
  const Dispersion& sign = c.dispersions[4];
  EXPECT_EQ(sign.key, "scenario.wind.gust.sign");
  ASSERT_EQ(sign.values, (std::vector<double>{1.0, -1.0}));
  EXPECT_EQ(sign.weights, (std::vector<double>{0.5, 0.5}));
  int down = 0;
  for (std::int64_t i = 0; i < c.runs; ++i) down += sample_values(c, i)[4] == -1.0 ? 1 : 0;
  EXPECT_NEAR(down, 500, 4.0 * std::sqrt(250.0));
  ASSERT_EQ(c.reference.size(), 1u);
  EXPECT_EQ(c.reference[0].path, "scenario.wind.enabled");
  EXPECT_EQ(c.reference[0].value, "false");
}

}  // namespace
}  // namespace hale::mc
