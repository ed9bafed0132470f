#include "models/wind_series.hpp"

#include <array>
#include <cmath>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::models {
namespace {
constexpr std::array<const char*, 3> kWindColumns = {"wind_north_mps", "wind_east_mps",
                                                     "wind_down_mps"};
}  // namespace

WindSeries::WindSeries(std::vector<double> time_s, const std::vector<Eigen::Vector3d>& wind_e,
                       const std::string& source)
    : time_s_(std::move(time_s)) {
  require_strictly_increasing(time_s_, source, "time_s", 2);
  if (wind_e.size() != time_s_.size()) {
    throw InputError(source, "wind", std::to_string(wind_e.size()) + " samples",
                     std::to_string(time_s_.size()) + " samples, one per time");
  }
  north_mps_.reserve(wind_e.size());
  east_mps_.reserve(wind_e.size());
  down_mps_.reserve(wind_e.size());
  for (std::size_t i = 0; i < wind_e.size(); ++i) {
    if (!wind_e[i].allFinite()) {
      throw InputError(source, "wind row " + std::to_string(i + 1), "a non-finite value",
                       "finite wind components");
    }
    north_mps_.push_back(wind_e[i].x());
    east_mps_.push_back(wind_e[i].y());
    down_mps_.push_back(wind_e[i].z());
  }
}

Eigen::Vector3d WindSeries::velocity_e(double time_s) const noexcept {
  if (time_s_.empty() || !(time_s >= time_s_.front() && time_s <= time_s_.back()))
    return Eigen::Vector3d::Zero();
  const Segment s = locate(time_s_, time_s);
  return {interpolate(north_mps_, s), interpolate(east_mps_, s), interpolate(down_mps_, s)};
}

WindSeries load_wind_series(const std::string& csv_path) {
  const CsvTable csv = read_csv(csv_path);
  bool any_wind = false;
  for (const auto& name : csv.columns) {
    bool known = name == "time_s";
    for (const char* w : kWindColumns) {
      known = known || name == w;
      any_wind = any_wind || name == w;
    }
    if (!known) {
      throw InputError(csv_path, name, "<unknown column>",
                       "time_s, wind_north_mps, wind_east_mps or wind_down_mps");
    }
  }
  if (!any_wind) {
    throw InputError(csv_path, "wind_north_mps", "<missing column>",
                     "at least one of wind_north_mps, wind_east_mps, wind_down_mps");
  }
  const Eigen::VectorXd t = csv.col_in("time_s", csv_path, -1e6, 1e6);
  std::vector<Eigen::Vector3d> wind(static_cast<std::size_t>(t.size()), Eigen::Vector3d::Zero());
  for (int k = 0; k < 3; ++k) {
    if (!csv.has(kWindColumns[static_cast<std::size_t>(k)])) continue;
    // Beyond 100 m/s no takeoff, and no atmospheric wind, is meant.
    const Eigen::VectorXd c =
        csv.col_in(kWindColumns[static_cast<std::size_t>(k)], csv_path, -100.0, 100.0);
    for (Eigen::Index i = 0; i < c.size(); ++i) wind[static_cast<std::size_t>(i)](k) = c(i);
  }
  return {std::vector<double>(t.data(), t.data() + t.size()), wind, csv_path};
}

void write_wind_series(const std::string& csv_path, const WindSeries& series) {
  Eigen::MatrixXd values(static_cast<Eigen::Index>(series.size()), 4);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    values(r, 0) = series.time_s()[i];
    values.block<1, 3>(r, 1) = series.sample_e(i).transpose();
  }
  write_csv_file(csv_path, {"time_s", "wind_north_mps", "wind_east_mps", "wind_down_mps"}, values);
}

}  // namespace hale::models
