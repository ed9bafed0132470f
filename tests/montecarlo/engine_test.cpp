// The engine end to end with the synthetic takeoff: determinism over threads, failures recorded,
// resume after an interruption, deviation metrics and summary against their definitions.
#include "montecarlo/engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "montecarlo/command.hpp"
#include "montecarlo/sampling.hpp"
#include "tests/montecarlo/synthetic_takeoff.hpp"

namespace hale::mc {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kFiles = {"records.jsonl", "records.csv", "summary.json",  "cdf.csv",
                                         "envelope.csv",  "metrics.csv", "reference.json"};

std::string takeoff_file() { return std::string(HALE_SOURCE_DIR) + "/data/campaigns/takeoff.yaml"; }

Campaign takeoff(std::int64_t runs) {
  Campaign c = load_campaign(takeoff_file(), testing::synthetic_nominal);
  c.runs = runs;
  return c;
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(HALE_BINARY_DIR) / "tests" / "montecarlo" / "engine" / name;
  fs::remove_all(dir);
  return dir.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

EngineOptions options_for(const std::string& dir, int threads) {
  EngineOptions o;
  o.out_dir = dir;
  o.threads = threads;
  return o;
}

RunFunction synthetic(int fail_every = 0) {
  testing::SyntheticOptions s;
  s.fail_every = fail_every;
  return [s](const RunCase& c) { return testing::synthetic_takeoff(c, s); };
}

void expect_same_files(const std::string& a, const std::string& b) {
  for (const auto& f : kFiles) {
    const std::string x = read(a + "/" + f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == read(b + "/" + f)) << f << " differs between " << a << " and " << b;
  }
}

TEST(Engine, OneAndTwoThreadsWriteIdenticalBytes) {
  const Campaign c = takeoff(64);
  const std::string one = fresh_dir("threads1");
  const std::string two = fresh_dir("threads2");
  // An irregular run time makes the two-thread schedule differ from the index order.
  const RunFunction uneven = [](const RunCase& rc) {
    if (rc.index % 5 == 0) {
      volatile double spin = 0.0;
      for (int i = 0; i < 200000; ++i) spin = spin + std::sqrt(static_cast<double>(i));
    }
    return testing::synthetic_takeoff(rc, {.fail_every = 9});
  };
  ASSERT_EQ(run_campaign(c, uneven, options_for(one, 1)).state, CampaignState::kComplete);
  ASSERT_EQ(run_campaign(c, uneven, options_for(two, 2)).state, CampaignState::kComplete);
  expect_same_files(one, two);
}

// A thread count far beyond the processors (the OpenMP runtime cannot create 100000 threads and
// crashed) is bounded by the runs and the processors, and writes the same bytes.
TEST(Engine, AbsurdThreadCountIsBoundedAndWritesTheSameBytes) {
  const Campaign c = takeoff(12);
  const std::string one = fresh_dir("threads_one");
  const std::string many = fresh_dir("threads_many");
  const RunFunction run = [](const RunCase& rc) { return testing::synthetic_takeoff(rc); };
  ASSERT_EQ(run_campaign(c, run, options_for(one, 1)).state, CampaignState::kComplete);
  ASSERT_EQ(run_campaign(c, run, options_for(many, 100000)).state, CampaignState::kComplete);
  expect_same_files(one, many);
}

TEST(Engine, DivergedAndThrowingRunsAreRecordedAndTheOthersComplete) {
  const Campaign c = takeoff(20);
  const std::string dir = fresh_dir("failures");
  const RunFunction run = [](const RunCase& rc) {
    if (rc.index == 3) {
      RunResult r;
      r.status = RunStatus::kDiverged;
      r.reason = "pitch rate beyond 10 rad/s at t = 9.1 s";
      return r;
    }
    if (rc.index == 11) throw std::runtime_error("matrix not positive definite");
    if (rc.index == 12) {  // an ok run on the wrong grid breaks the contract
      RunResult r = testing::synthetic_takeoff(rc);
      r.time_s.pop_back();
      r.channels["altitude_m"].pop_back();
      return r;
    }
    if (rc.index == 13) {
      RunResult r = testing::synthetic_takeoff(rc);
      r.metrics["peak_alpha_rad"] = std::nan("");
      return r;
    }
    return testing::synthetic_takeoff(rc);
  };
  const CampaignOutcome out = run_campaign(c, run, options_for(dir, 2));
  ASSERT_EQ(out.state, CampaignState::kComplete);
  EXPECT_EQ(out.ran, 20);
  const auto& s = out.summary;
  EXPECT_EQ(s["ok"].get<int>(), 16);
  EXPECT_EQ(s["failures"]["count"].get<int>(), 4);
  EXPECT_EQ(s["failures"]["by_status"]["diverged"].get<int>(), 1);
  EXPECT_EQ(s["failures"]["by_status"]["error"].get<int>(), 1);
  EXPECT_EQ(s["failures"]["by_status"]["invalid_result"].get<int>(), 2);

  std::ifstream in(dir + "/records.jsonl");
  std::string line;
  std::vector<nlohmann::json> records;
  while (std::getline(in, line)) records.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(records.size(), 20u);
  EXPECT_EQ(records[3]["status"], "diverged");
  EXPECT_EQ(records[3]["reason"], "pitch rate beyond 10 rad/s at t = 9.1 s");
  EXPECT_EQ(records[11]["reason"], "matrix not positive definite");
  EXPECT_NE(records[12]["reason"].get<std::string>().find("time grid"), std::string::npos);
  EXPECT_NE(records[13]["reason"].get<std::string>().find("peak_alpha_rad"), std::string::npos);
  for (std::size_t i = 0; i < records.size(); ++i)
    EXPECT_EQ(records[i]["index"].get<std::size_t>(), i);
}

TEST(Engine, InputErrorOfARunStopsTheCampaign) {
  const Campaign c = takeoff(10);
  const RunFunction run = [](const RunCase& rc) -> RunResult {
    if (rc.index == 4) throw InputError("aircraft.yaml", "mass.mass_kg", "-1", "a number > 0");
    return testing::synthetic_takeoff(rc);
  };
  EXPECT_THROW((void)run_campaign(c, run, options_for(fresh_dir("input_error"), 2)), InputError);
}

TEST(Engine, DeviationIsTheDifferenceToTheReferenceRun) {
  // Each run adds a known offset history f_i(t) = a_i sin(t) to the nominal altitude, so
  // dev(t_end) = a_i sin(t_end) and max |dev| = |a_i| max |sin(t)| over the grid.
  const Campaign c = takeoff(6);
  const RunFunction run = [](const RunCase& rc) {
    RunCase nominal = rc;
    nominal.overrides = {{"scenario.wind.enabled", "false"}};
    RunResult r = testing::synthetic_takeoff(nominal);
    const double a = rc.index < 0 ? 0.0 : 0.5 * static_cast<double>(rc.index) - 1.0;
    for (std::size_t i = 0; i < r.time_s.size(); ++i)
      r.channels["altitude_m"][i] += a * std::sin(r.time_s[i]);
    return r;
  };
  const CampaignOutcome out = run_campaign(c, run, options_for(fresh_dir("deviation"), 1));
  ASSERT_EQ(out.state, CampaignState::kComplete);
  const std::string text =
      read(std::string(HALE_BINARY_DIR) + "/tests/montecarlo/engine/deviation/records.jsonl");
  std::istringstream lines(text);
  std::string line;
  constexpr double kRoundOff = 1e-12;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    const double a = 0.5 * j["index"].get<double>() - 1.0;
    EXPECT_NEAR(j["deviation_end"].get<double>(), a * std::sin(15.0), kRoundOff);
    // sin reaches its maximum 1 near t = pi/2 + k pi; the grid (0.05 s) holds t = 1.55 and 1.6.
    double grid_max = 0.0;
    for (int i = 0; i <= 300; ++i) grid_max = std::max(grid_max, std::abs(std::sin(i * 0.05)));
    EXPECT_NEAR(j["deviation_max_abs"].get<double>(), std::abs(a) * grid_max, kRoundOff);
  }
}

TEST(Engine, StoppedCampaignResumesToTheUninterruptedResult) {
  const Campaign c = takeoff(40);
  const std::string whole = fresh_dir("whole");
  ASSERT_EQ(run_campaign(c, synthetic(6), options_for(whole, 2)).state, CampaignState::kComplete);

  const std::string parts = fresh_dir("parts");
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  const RunFunction stopping = [&](const RunCase& rc) {
    if (++calls == 15) stop.store(true);
    return testing::synthetic_takeoff(rc, {.fail_every = 6});
  };
  EngineOptions o = options_for(parts, 2);
  o.stop = &stop;
  const CampaignOutcome first = run_campaign(c, stopping, o);
  EXPECT_EQ(first.state, CampaignState::kInterrupted);
  EXPECT_LT(first.ran, 40);
  EXPECT_FALSE(fs::exists(parts + "/summary.json"));

  // Without --resume the journal is not overwritten.
  EXPECT_THROW((void)run_campaign(c, synthetic(6), options_for(parts, 2)), InputError);
  // A torn last line, as a power cut in the middle of a write leaves it.
  {
    std::ofstream j(parts + "/journal.jsonl", std::ios::app | std::ios::binary);
    j << R"({"index":39,"status":"ok","reason":"","samp)";
  }
  EngineOptions again = options_for(parts, 1);
  again.resume = true;
  const CampaignOutcome second = run_campaign(c, synthetic(6), again);
  EXPECT_EQ(second.state, CampaignState::kComplete);
  EXPECT_EQ(second.resumed, first.ran);
  EXPECT_EQ(second.resumed + second.ran, 40);
  expect_same_files(whole, parts);

  // A different seed must not continue this journal.
  Campaign other = c;
  other.master_seed += 1;
  EXPECT_THROW((void)run_campaign(other, synthetic(6), again), InputError);
}

TEST(Engine, ExtendingTheRunCountKeepsFinishedRuns) {
  const std::string dir = fresh_dir("extend");
  ASSERT_EQ(run_campaign(takeoff(10), synthetic(), options_for(dir, 2)).state,
            CampaignState::kComplete);
  EngineOptions o = options_for(dir, 2);
  o.resume = true;
  const CampaignOutcome more = run_campaign(takeoff(25), synthetic(), o);
  EXPECT_EQ(more.resumed, 10);
  EXPECT_EQ(more.ran, 15);
  const std::string fresh = fresh_dir("extend_fresh");
  ASSERT_EQ(run_campaign(takeoff(25), synthetic(), options_for(fresh, 1)).state,
            CampaignState::kComplete);
  expect_same_files(dir, fresh);
}

TEST(Engine, ReferenceFailureIsReportedNotThrown) {
  const RunFunction run = [](const RunCase& rc) {
    RunResult r = testing::synthetic_takeoff(rc);
    if (rc.index < 0) {
      r.status = RunStatus::kSolverError;
      r.reason = "CVODE: too much work";
    }
    return r;
  };
  const CampaignOutcome out = run_campaign(takeoff(5), run, options_for(fresh_dir("ref"), 1));
  EXPECT_EQ(out.state, CampaignState::kReferenceFailed);
  EXPECT_NE(out.reason.find("too much work"), std::string::npos) << out.reason;
}

TEST(Engine, SummaryCountsAndProbabilitiesFollowTheRecords) {
  const std::string dir = fresh_dir("summary");
  Campaign c = takeoff(200);
  c.deviation.bound = 0.4;  // inside the synthetic range of |dev(t_end)|, about 0.2 to 0.6 m
  const CampaignOutcome out = run_campaign(c, synthetic(10), options_for(dir, 2));
  ASSERT_EQ(out.state, CampaignState::kComplete);
  std::ifstream in(dir + "/records.jsonl");
  std::string line;
  std::vector<double> ends;
  std::size_t failed = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["status"] == "ok")
      ends.push_back(j["deviation_end"].get<double>());
    else
      ++failed;
  }
  EXPECT_EQ(failed, 20u);
  std::size_t beyond = 0;
  for (const double e : ends) beyond += std::abs(e) > 0.4 ? 1U : 0U;
  const auto& b = out.summary["deviation"]["bound"]["end_beyond"];
  EXPECT_EQ(b["count"].get<std::size_t>(), beyond);
  EXPECT_EQ(b["of"].get<std::size_t>(), ends.size());
  EXPECT_GT(beyond, 0u);
  EXPECT_LT(beyond, ends.size());
  const auto& cons = out.summary["deviation"]["bound"]["end_beyond_or_failed"];
  EXPECT_EQ(cons["count"].get<std::size_t>(), beyond + failed);
  const auto& end = out.summary["deviation"]["end"];
  std::sort(ends.begin(), ends.end());
  EXPECT_EQ(end["min"].get<double>(), ends.front());
  EXPECT_EQ(end["max"].get<double>(), ends.back());
  EXPECT_DOUBLE_EQ(end["quantiles"]["0.5"].get<double>(), 0.5 * (ends[89] + ends[90]));  // n = 180
  EXPECT_NEAR(end["dkw_epsilon"].get<double>(), std::sqrt(std::log(40.0) / 360.0), 1e-15);
}

TEST(Engine, ConstantEnergyGustsHaveTheEquation17Energy) {
  // Every recorded gust: E_g = 3/4 U_ds^2 H equals the campaign's energy (1.2) for its sampled H.
  const std::string dir = fresh_dir("energy");
  ASSERT_EQ(run_campaign(takeoff(100), synthetic(), options_for(dir, 2)).state,
            CampaignState::kComplete);
  std::ifstream in(dir + "/records.jsonl");
  std::string line;
  constexpr double kRelative = 1e-9;
  double h_min = 1e9;
  double h_max = 0.0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    const double h = j["samples"]["scenario.wind.gust.gradient_m"].get<double>();
    const double u = j["metrics"]["gust_amplitude_mps"].get<double>();
    EXPECT_NEAR(0.75 * u * u * h, 1.2, 1.2 * kRelative);
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
  }
  EXPECT_LT(h_min, 8.0);  // the gust lengths do vary over [5, 35] m
  EXPECT_GT(h_max, 32.0);
}

TEST(Command, OnlyReproducesOneRunAndDryRunWritesTheSampledTable) {
  const std::string dir = fresh_dir("command");
  CampaignOptions o;
  o.campaign_file = takeoff_file();
  o.runs = 30;
  o.out_dir = dir;
  o.quiet = true;
  o.json = true;
  const auto bind = [](const std::string&) {
    return CampaignBinding{testing::synthetic_nominal, synthetic(), ""};
  };
  std::ostringstream ignored;
  ASSERT_EQ(run_campaign_command(o, bind, ignored), 0);

  std::ifstream in(dir + "/records.jsonl");
  std::string line;
  for (int i = 0; i <= 17; ++i) std::getline(in, line);
  CampaignOptions only = o;
  only.only = 17;
  std::ostringstream one;
  ASSERT_EQ(run_campaign_command(only, bind, one), 0);
  EXPECT_EQ(one.str(), line + "\n");

  CampaignOptions dry = o;
  dry.dry_run = true;
  dry.out_dir = fresh_dir("dry");
  std::ostringstream msg;
  ASSERT_EQ(run_campaign_command(dry, bind, msg), 0);
  std::ifstream table(dry.out_dir + "/samples.csv");
  std::string header;
  std::getline(table, header);
  EXPECT_EQ(
      header,
      "run_index,scenario.initial.veas_mps,aircraft.uncertainty.cm_alpha_factor,"
      "aircraft.uncertainty.cm_q_factor,scenario.wind.gust.gradient_m,scenario.wind.gust.sign");
  std::string row;
  for (int i = 0; i <= 17; ++i) std::getline(table, row);
  const auto record = nlohmann::json::parse(line);
  std::istringstream cells(row);
  std::string cell;
  std::getline(cells, cell, ',');
  EXPECT_EQ(cell, "17");
  for (const char* key : {"scenario.initial.veas_mps", "aircraft.uncertainty.cm_alpha_factor",
                          "aircraft.uncertainty.cm_q_factor", "scenario.wind.gust.gradient_m"}) {
    std::getline(cells, cell, ',');
    EXPECT_EQ(std::stod(cell), record["samples"][key].get<double>()) << key;
  }

  CampaignOptions bad = o;
  bad.only = 30;
  EXPECT_THROW((void)run_campaign_command(bad, bind, msg), InputError);
  bad = o;
  bad.set = {"scenario.initial.veas_mps=12"};
  EXPECT_THROW((void)run_campaign_command(bad, bind, msg), InputError);
}

TEST(Progress, PlainLinesAndBarShowRunsRateAndEta) {
  std::ostringstream out;
  Progress p(out, Progress::Mode::kLines, 100, 20, 5.0);
  p.update(10, 2.0);
  p.update(11, 3.0);  // within the interval: no line
  p.update(40, 8.0);
  EXPECT_EQ(out.str(),
            "mc: 30/120 runs  5.0 runs/s  ETA 18 s\nmc: 60/120 runs  5.0 runs/s  ETA 12 s\n");
  // 70 of 120 runs: 17.5 of 30 columns, rounded to 18.
  EXPECT_EQ(p.describe(50, 10.0, true).substr(0, 33),
            "[" + std::string(18, '#') + std::string(12, '-') + "] ");
  std::ostringstream quiet;
  Progress q(quiet, Progress::Mode::kQuiet, 10, 0);
  q.update(5, 1.0);
  q.finish(10, 2.0);
  EXPECT_TRUE(quiet.str().empty());
}

}  // namespace
}  // namespace hale::mc
