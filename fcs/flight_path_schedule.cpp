#include "fcs/flight_path_schedule.hpp"

#include <algorithm>
#include <cmath>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::fcs {
namespace {
std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

FlightPathSchedule::FlightPathSchedule(std::vector<double> time_s, std::vector<double> veas_mps,
                                       std::vector<double> climb_rate_mps,
                                       const std::string& source)
    : time_s_(std::move(time_s)),
      veas_mps_(std::move(veas_mps)),
      climb_rate_mps_(std::move(climb_rate_mps)) {
  if (time_s_.empty()) throw InputError(source, "time_s", "<no rows>", "at least one row");
  if (veas_mps_.size() != time_s_.size() ||
      (!climb_rate_mps_.empty() && climb_rate_mps_.size() != time_s_.size()))
    throw InputError(source + ": columns time_s, veas_mps, climb_rate_mps differ in length");
  for (std::size_t i = 0; i < time_s_.size(); ++i) {
    const std::string row = std::to_string(i + 1);
    if (!std::isfinite(time_s_[i]) || (i > 0 && !(time_s_[i] > time_s_[i - 1])))
      throw InputError(source, "time_s (row " + row + ")", std::to_string(time_s_[i]),
                       "finite, strictly increasing times");
    if (!(veas_mps_[i] > 0.0) || !std::isfinite(veas_mps_[i]))
      throw InputError(source, "veas_mps (row " + row + ")", std::to_string(veas_mps_[i]),
                       "a finite speed > 0");
    if (!climb_rate_mps_.empty() && !std::isfinite(climb_rate_mps_[i]))
      throw InputError(source, "climb_rate_mps (row " + row + ")",
                       std::to_string(climb_rate_mps_[i]), "a finite climb rate");
  }
}

FlightPathSchedule FlightPathSchedule::from_csv(const std::string& path) {
  const CsvTable t = read_csv(path);
  t.allow_only(path, {"time_s", "veas_mps", "climb_rate_mps"});
  // The envelope of the scenario's speeds; climb rates of the aircraft's order (a few m/s).
  constexpr double kMaxVeasMps = 100.0, kMaxClimbRateMps = 50.0;
  std::vector<double> climb;
  if (t.has("climb_rate_mps"))
    climb = to_vector(t.col_in("climb_rate_mps", path, -kMaxClimbRateMps, kMaxClimbRateMps));
  return {to_vector(t.col_in("time_s", path, 0.0, 1e6)),
          to_vector(t.col_in("veas_mps", path, 0.0, kMaxVeasMps)), std::move(climb), path};
}

FlightPathCommand FlightPathSchedule::at(double time_s) const {
  FlightPathCommand c;
  c.climb_rate_given = has_climb_rate();
  // The end values before the first and after the last time (one row: constant).
  auto value = [&](const std::vector<double>& v) {
    return time_s_.size() < 2 ? v.front() : interpolate(v, locate_clamped(time_s_, time_s));
  };
  c.veas_mps = value(veas_mps_);
  if (c.climb_rate_given) c.climb_rate_mps = value(climb_rate_mps_);
  return c;
}

}  // namespace hale::fcs
