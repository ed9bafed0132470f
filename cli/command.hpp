#pragma once
// Each verb of the `hale` CLI lives in its own cmd_<verb>.cpp and registers itself here, so adding
// a verb touches no other file. A verb returns its exit code: 0 success, 1 a failed check (for
// example a regression), 2 bad input (thrown as hale::InputError and reported by main), 3 an
// internal error (reported by main), 4 a simulation that did not reach its end time (its outputs
// up to there are written; status and reason on stderr).
#include <string>
#include <vector>

namespace hale::cli {

inline constexpr int kExitRunFailed = 4;

using VerbFunction = int (*)(const std::vector<std::string>& args);

struct Verb {
  const char* name;
  const char* summary;
  VerbFunction run;
};

bool register_verb(const Verb& verb);
const std::vector<Verb>& verbs();

}  // namespace hale::cli

// Place at namespace scope in cmd_<verb>.cpp.
#define HALE_REGISTER_VERB(name, summary, function)   \
  static const bool hale_verb_registered_##function = \
      ::hale::cli::register_verb({name, summary, function})
