#include "montecarlo/command.hpp"

#include <charconv>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/interrupt.hpp"
#include "montecarlo/engine.hpp"
#include "montecarlo/sampling.hpp"

namespace hale::mc {
namespace po = boost::program_options;

void add_campaign_options(po::options_description& desc, CampaignOptions& o) {
  desc.add_options()("campaign", po::value<std::string>(&o.campaign_file)->required(),
                     "campaign file (YAML)")(
      "runs", po::value<std::int64_t>()->notifier([&o](std::int64_t v) { o.runs = v; }),
      "number of runs (default: the file's)")(
      "threads", po::value<int>(&o.threads)->default_value(0), "OpenMP threads (0: all)")(
      "seed", po::value<std::string>()->notifier([&o](const std::string& s) {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || end != s.data() + s.size())
          throw InputError("--seed", "", s, "an integer in [0, 2^64)");
        o.seed = v;
      }),
      "master seed (default: the file's)")(
      "out", po::value<std::string>(&o.out_dir)->default_value(o.out_dir), "output folder")(
      "resume", po::bool_switch(&o.resume), "continue the campaign recorded in --out")(
      "only", po::value<std::int64_t>()->notifier([&o](std::int64_t v) { o.only = v; }),
      "run this one index alone and print its record")(
      "bound", po::value<double>()->notifier([&o](double v) { o.bound = v; }),
      "deviation bound for the exceedance count (unit of the channel, metres for altitude)")(
      "quiet", po::bool_switch(&o.quiet), "no progress on stderr")(
      "dry-run", po::bool_switch(&o.dry_run), "write the sampled table only (samples.csv)")(
      "json", po::bool_switch(&o.json), "print the summary as JSON on stdout")(
      "set", po::value<std::vector<std::string>>(&o.set)->composing(),
      "key.path=value for every run (repeatable)");
}

void apply_options(Campaign& c, const CampaignOptions& o) {
  if (o.runs) {
    if (*o.runs < 1 || *o.runs > kMaxRuns)
      throw InputError("hale mc", "--runs", std::to_string(*o.runs),
                       "an integer in [1, " + std::to_string(kMaxRuns) + "]");
    c.runs = *o.runs;
  }
  if (o.seed) c.master_seed = *o.seed;
  if (o.bound) {
    // In the channel's unit (metres of altitude): beyond 1e6 no deviation is meant.
    if (!(*o.bound > 0.0 && *o.bound <= 1e6))
      throw InputError("hale mc", "--bound", (std::ostringstream() << *o.bound).str(),
                       "a number in (0, 1e6]");
    c.deviation.bound = *o.bound;
    c.deviation.has_bound = true;
  }
  if (o.threads < 0)
    throw InputError("--threads", "", std::to_string(o.threads), "an integer >= 0");
  for (const auto& text : o.set) {
    const Override item = parse_override(text);
    for (const auto& d : c.dispersions) {
      if (d.key == item.path) {
        throw InputError("--set", item.path, item.value,
                         "a key that " + c.file + " does not disperse");
      }
    }
    c.common.push_back(item);
  }
}

void record_data_files(Campaign& campaign, const CampaignBinding& binding) {
  campaign.data_identity = binding.data_identity;
  campaign.data_files.clear();
  if (!binding.load_data) return;
  // The reference case and one dispersed case: the files a run reads can depend on its overrides
  // (the reference turns the wind off, and with it the wind series).
  const InputRecorder recorder;
  binding.load_data(reference_case(campaign));
  binding.load_data(make_case(campaign, 0, sample_values(campaign, 0)));
  campaign.data_files = relative_data_files(recorder.files(), campaign_folder(campaign));
}

namespace {

void check_channel(const Campaign& campaign, const CampaignBinding& binding) {
  if (binding.channels.empty()) return;
  std::string list;
  for (const auto& name : binding.channels) {
    if (name == campaign.deviation.channel) return;
    list += (list.empty() ? "" : ", ") + name;
  }
  throw InputError(campaign.file, "deviation.channel", campaign.deviation.channel,
                   "a channel the runs record: " + list);
}

}  // namespace

Campaign prepare_campaign(const CampaignOptions& o, const BindFunction& bind,
                          CampaignBinding& binding, bool record_data) {
  if (o.campaign_file.empty()) throw InputError("--campaign", "", "", "a campaign file");
  const std::string scenario = scenario_file_of(o.campaign_file);
  try {
    binding = bind(scenario);
  } catch (const InputError&) {
    // `scenario` is optional for a binding that needs none; one that does fails on the empty path.
    if (scenario.empty())
      throw InputError(o.campaign_file, "scenario", "<missing>",
                       "the scenario file the runs fly, relative to the campaign file");
    throw;
  }
  Campaign campaign = load_campaign(o.campaign_file, binding.nominal);
  check_channel(campaign, binding);
  apply_options(campaign, o);
  campaign.data_identity = binding.data_identity;
  if (record_data) record_data_files(campaign, binding);
  return campaign;
}

namespace {

void print_outcome(const CampaignOutcome& r, const std::string& out_dir, std::ostream& out) {
  const auto& s = r.summary;
  out << "campaign " << s.value("campaign", std::string()) << ": " << r.runs << " runs ("
      << r.resumed << " resumed), " << s["ok"].get<std::size_t>() << " ok, "
      << s["failures"]["count"].get<std::size_t>() << " failed";
  for (const auto& [word, count] : s["failures"]["by_status"].items())
    out << " [" << word << " " << count.get<std::size_t>() << "]";
  out << ", " << r.wall_s << " s\n";
  const auto& end = s["deviation"]["end"];
  if (end.contains("quantiles")) {
    out << "dev(t_end) of " << s["deviation"]["channel"].get<std::string>() << ":";
    for (const auto& [p, v] : end["quantiles"].items()) out << " q" << p << "=" << v.get<double>();
    out << "\n";
  }
  out << "results in " << out_dir << "\n";
}

}  // namespace

int run_campaign_command(const CampaignOptions& o, const BindFunction& bind, std::ostream& out,
                         const CampaignExecution& execution) {
  // The data files join the fingerprint of the journal: only a campaign that runs needs them.
  CampaignBinding binding;
  const Campaign campaign = prepare_campaign(o, bind, binding, !o.dry_run && !o.only);

  if ((o.dry_run || o.only) && !execution.primary) return 0;
  if (o.dry_run) {
    prepare_output_folder(o.out_dir, "--out");
    const std::string path = o.out_dir + "/samples.csv";
    write_text_file(path, sample_table_csv(campaign));
    out << "sampled table of " << campaign.runs << " runs written to " << path << "\n";
    return 0;
  }

  if (o.only) {
    if (*o.only < 0 || *o.only >= campaign.runs) {
      throw InputError("--only", "", std::to_string(*o.only),
                       "a run index in [0, " + std::to_string(campaign.runs) + ")");
    }
    RunResult nominal = binding.run(reference_case(campaign));
    ReferenceRun reference;
    std::string reason;
    if (!make_reference(campaign, nominal, reference, reason)) {
      std::cerr << "mc: " << reason << "\n";
      return 1;
    }
    RunRecord record;
    execute_run(campaign, binding.run, reference, *o.only, nullptr, record);
    out << to_json(campaign, record).dump(o.json ? -1 : 2) << "\n";
    return 0;
  }

  const InterruptGuard guard;
  EngineOptions engine;
  prepare_output_folder(o.out_dir, "--out");  // before the first run
  engine.out_dir = o.out_dir;
  engine.threads = o.threads;
  engine.resume = o.resume;
  engine.progress = Progress::mode_for(o.quiet || !execution.primary, STDERR_FILENO);
  engine.stop = &InterruptGuard::flag();
  const CampaignOutcome outcome = execution.run(campaign, binding.run, engine);
  if (!execution.primary) {
    if (outcome.state == CampaignState::kInterrupted) return kExitInterrupted;
    return outcome.state == CampaignState::kComplete ? 0 : 1;
  }
  switch (outcome.state) {
    case CampaignState::kReferenceFailed:
      std::cerr << "mc: " << outcome.reason << "\n";
      return 1;
    case CampaignState::kInterrupted:
      std::cerr << "mc: interrupted after " << outcome.ran << " runs; "
                << (outcome.resumed + outcome.ran) << " of " << outcome.runs << " are in "
                << o.out_dir << " (continue with --resume)\n";
      return kExitInterrupted;
    case CampaignState::kComplete:
      break;
  }
  if (o.json) {
    out << outcome.summary.dump(2) << "\n";
  } else {
    print_outcome(outcome, o.out_dir, out);
  }
  return 0;
}

}  // namespace hale::mc
