#include "models/sensor.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace hale::models {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// Ranges of the channel keys, in the file's units (deg, deg/s, m, m/s): far beyond any sensor of
// an aircraft, so that only a typo (a unit slip, a lost minus, an extra digit) is refused.
constexpr double kMaxDelayS = 1.0;
constexpr double kMaxFilterFrequencyRadps = 1e4;
constexpr double kMaxNoiseDensity = 1e3;  // <u>/sqrt(Hz)
constexpr double kMaxBias = 1e3;          // |bias| in <u>

struct ChannelInfo {
  std::string_view name;
  std::string_view si_unit;
  std::string_view file_unit;  // unit word in the YAML key names
  double file_to_si;
};

constexpr std::array<ChannelInfo, kSensorChannelCount> kChannels = {{
    {"pitch_rate", "rad/s", "dps", kRadPerDeg},
    {"pitch", "rad", "deg", kRadPerDeg},
    {"roll", "rad", "deg", kRadPerDeg},
    {"roll_rate", "rad/s", "dps", kRadPerDeg},
    {"yaw_rate", "rad/s", "dps", kRadPerDeg},
    {"veas", "m/s", "mps", 1.0},
    {"altitude", "m", "m", 1.0},
    {"climb_rate", "m/s", "mps", 1.0},
}};

SensorParams load_channel(const YamlMap& map, const ChannelInfo& info) {
  const std::string noise_key = "noise_" + std::string(info.file_unit) + "_per_sqrt_hz";
  const std::string bias_key = "bias_" + std::string(info.file_unit);
  map.allow_only(
      {"delay_s", "filter_natural_frequency_radps", "filter_damping", noise_key, bias_key});
  SensorParams p;
  p.delay_s = map.number_in("delay_s", 0.0, kMaxDelayS);
  p.filter_natural_frequency_radps =
      map.number_in("filter_natural_frequency_radps", 0.0, kMaxFilterFrequencyRadps);
  p.filter_damping = map.number_in("filter_damping", 0.05, 5.0, 0.7);
  p.noise_density = map.number_in(noise_key, 0.0, kMaxNoiseDensity) * info.file_to_si;
  p.bias = map.number_in(bias_key, -kMaxBias, kMaxBias, 0.0) * info.file_to_si;
  return p;
}

}  // namespace

std::string_view sensor_channel_name(SensorChannel channel) noexcept {
  return kChannels[static_cast<std::size_t>(channel)].name;
}

std::string_view sensor_channel_unit(SensorChannel channel) noexcept {
  return kChannels[static_cast<std::size_t>(channel)].si_unit;
}

SensorSuite load_sensors(const YamlMap& root) {
  root.allow_only(
      {"pitch_rate", "pitch", "roll", "roll_rate", "yaw_rate", "veas", "altitude", "climb_rate"});
  SensorSuite suite;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i)
    suite.channels[i] = load_channel(root.map(std::string(kChannels[i].name)), kChannels[i]);
  return suite;
}

SensorFilterDerivative sensor_filter_derivative(const SensorParams& params, double measured,
                                                double output, double output_rate) noexcept {
  const double w = params.filter_natural_frequency_radps;
  if (w <= 0.0) return {};
  return {output_rate, w * w * (measured - output) - 2.0 * params.filter_damping * w * output_rate};
}

double sensor_filter_output(const SensorParams& params, double measured,
                            double output_state) noexcept {
  return params.filter_natural_frequency_radps > 0.0 ? output_state : measured;
}

long SampleDelay::delay_samples(double delay_s, double sample_period_s) noexcept {
  return std::lround(delay_s / sample_period_s);
}

SampleDelay::SampleDelay(double delay_s, double sample_period_s)
    : sample_period_s_(sample_period_s) {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw InputError("sample delay: sample period " + std::to_string(sample_period_s) +
                     " s, expected a period > 0");
  }
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s))
    throw InputError("sample delay: delay " + std::to_string(delay_s) + " s, expected >= 0");
  const long n = delay_samples(delay_s, sample_period_s);
  if (n > static_cast<long>(kCapacity) - 1) {
    throw InputError("sample delay: delay " + std::to_string(delay_s) + " s is " +
                     std::to_string(n) + " samples, expected at most " +
                     std::to_string(kCapacity - 1));
  }
  samples_ = static_cast<std::size_t>(n);
}

void SampleDelay::reset(double value) noexcept {
  buffer_.fill(value);
  head_ = 0;
}

double SampleDelay::push(double sample) noexcept {
  // head_ is where the newest sample goes; the one N slots behind it is N pushes old.
  buffer_[head_] = sample;
  const double out = buffer_[(head_ + kCapacity - samples_) % kCapacity];
  head_ = (head_ + 1) % kCapacity;
  return out;
}

double SampleDelay::delay_s() const noexcept {
  return static_cast<double>(samples_) * sample_period_s_;
}

FirstOrderSystem pade_first_order(double delay_s) noexcept {
  if (!(delay_s > 0.0)) return {-1.0, 0.0, 0.0, 1.0};
  return {-2.0 / delay_s, 1.0, 4.0 / delay_s, -1.0};
}

SensorNoise::SensorNoise(const SensorSuite& sensors, double sample_period_s,
                         std::uint64_t master_seed, std::uint64_t run_index)
    : engine_(make_engine(master_seed, run_index, RandomStream::kSensorNoise)) {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw InputError("sensor noise: sample period " + std::to_string(sample_period_s) +
                     " s, expected a period > 0");
  }
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    sigma_[i] = sensors.channels[i].noise_density / std::sqrt(2.0 * sample_period_s);
    bias_[i] = sensors.channels[i].bias;
  }
}

void SensorNoise::corrupt(SensorSample& values) noexcept {
  for (std::size_t i = 0; i < kSensorChannelCount; ++i)
    values[i] += bias_[i] + sigma_[i] * standard_normal(engine_);
}

}  // namespace hale::models
