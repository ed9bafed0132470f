#include "montecarlo/sampling.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "common/csv.hpp"
#include "common/random.hpp"

namespace hale::mc {

std::vector<double> sample_values(const Campaign& campaign, std::int64_t index) {
  RandomEngine engine =
      make_engine(campaign.master_seed, static_cast<std::uint64_t>(index), RandomStream::kSampling);
  std::vector<double> values;
  values.reserve(campaign.dispersions.size());
  for (const auto& d : campaign.dispersions) values.push_back(sample(d, engine));
  return values;
}

namespace {
RunCase base_case(const Campaign& campaign, std::int64_t index) {
  RunCase c;
  c.index = index;
  c.overrides = campaign.common;
  // The reference run is index -1 as an unsigned counter: its streams differ from every run's.
  const auto counter = static_cast<std::uint64_t>(index);
  c.sensor_noise_seed = derive_seed(campaign.master_seed, counter, RandomStream::kSensorNoise);
  c.turbulence_seed = derive_seed(campaign.master_seed, counter, RandomStream::kTurbulence);
  return c;
}
}  // namespace

RunCase make_case(const Campaign& campaign, std::int64_t index,
                  const std::vector<double>& samples) {
  RunCase c = base_case(campaign, index);
  for (std::size_t i = 0; i < campaign.dispersions.size(); ++i)
    c.overrides.push_back({campaign.dispersions[i].key, format_number(samples[i])});
  return c;
}

RunCase reference_case(const Campaign& campaign) {
  RunCase c = base_case(campaign, kReferenceIndex);
  c.overrides.insert(c.overrides.end(), campaign.reference.begin(), campaign.reference.end());
  return c;
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

std::string sample_table_csv(const Campaign& campaign) {
  std::ostringstream out;
  std::vector<std::string> cells{"run_index"};
  for (const auto& d : campaign.dispersions) cells.push_back(d.key);
  write_csv_row(out, cells);
  for (std::int64_t i = 0; i < campaign.runs; ++i) {
    cells.assign(1, std::to_string(i));
    for (const double v : sample_values(campaign, i)) cells.push_back(format_number(v));
    write_csv_row(out, cells);
  }
  return out.str();
}

}  // namespace hale::mc
