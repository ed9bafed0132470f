#include "iqc/lshade.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/interrupt.hpp"
#include "common/random.hpp"
#include "common/threads.hpp"

namespace hale::iqc {
namespace {

// A member whose value is unknown (it did not beat the best member when it was first tested)
// ranks last, below every member with a value; its trials must beat the best member. Among
// members without a value, a smaller violation ranks first (Deb's feasibility rule).
struct Member {
  std::vector<double> x;
  double f = std::numeric_limits<double>::infinity();
  double aux = std::numeric_limits<double>::quiet_NaN();
  double violation = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool resolved() const { return std::isfinite(f); }
  [[nodiscard]] bool ranks_before(const Member& other) const {
    if (resolved() || other.resolved()) return f < other.f;
    return violation < other.violation;
  }
  [[nodiscard]] LazyValue as_parent(const Member& best) const {
    return resolved() ? LazyValue{f, true, aux} : LazyValue{best.f, true, best.aux};
  }
  // Takes the value (or, without one, the violation) of an evaluation at x.
  void take(std::vector<double> at, const LazyValue& v) {
    x = std::move(at);
    f = v.beats ? v.value : std::numeric_limits<double>::infinity();
    violation = v.beats ? 0.0 : v.violation;
    if (v.beats && std::isfinite(v.aux)) aux = v.aux;
  }
};

// Whether an evaluation against its parent replaces the member: a value that beats (or ties) the
// parent's, or, while the parent has no value, a smaller violation. `gain` is the improvement
// that weights the success in the parameter memory.
bool replaces(const LazyValue& trial, const LazyValue& parent, const Member& member, double& gain) {
  if (trial.beats && trial.value <= parent.value) {
    gain = std::isfinite(parent.value) ? parent.value - trial.value : 1.0;
    return true;
  }
  if (trial.beats || std::isfinite(parent.value) || !(trial.violation <= member.violation))
    return false;
  gain = std::isfinite(member.violation) ? member.violation - trial.violation : 1.0;
  return true;
}

// Cauchy(location, scale) from one uniform draw.
double cauchy(RandomEngine& rng, double location, double scale) {
  return location + scale * std::tan(M_PI * (uniform01(rng) - 0.5));
}

std::size_t pick(RandomEngine& rng, std::size_t n) {
  return std::min(static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n)), n - 1);
}

// Whether the best member improved on the last generation's: its value by the relative
// resolution of its magnitude (for a negative best, b (1 - s) would lie above b and count every
// generation as an improvement), or, while neither has a value, its violation by that resolution.
bool improved(const Member& after, const Member& before, double resolution) {
  if (!after.resolved()) return after.violation < before.violation * (1.0 - resolution);
  if (!before.resolved()) return true;
  const double threshold =
      before.f >= 0.0 ? before.f * (1.0 - resolution) : before.f * (1.0 + resolution);
  return after.f < threshold;
}

double weighted_lehmer_mean(const std::vector<double>& s, const std::vector<double>& w) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    num += w[i] * s[i] * s[i];
    den += w[i] * s[i];
  }
  return den > 0.0 ? num / den : 0.0;
}

}  // namespace

LshadeResult lshade_minimize(const LazyObjective& objective, const std::vector<ParameterSpec>& box,
                             const LshadeOptions& opt,
                             const std::vector<std::vector<double>>& initial_guesses) {
  const std::size_t D = box.size();
  LshadeResult result;
  RandomEngine rng = make_engine(opt.seed, 0, RandomStream::kOptimizer);

  const int np_init =
      std::max(opt.np_init_per_dim * static_cast<int>(std::max<std::size_t>(D, 1)), opt.np_min);
  const int max_nfe = opt.max_evaluations > 0 ? opt.max_evaluations : 5 * np_init;

  std::vector<Member> pop(static_cast<std::size_t>(np_init));
  for (std::size_t i = 0; i < pop.size(); ++i) {
    pop[i].x.resize(D);
    if (i < initial_guesses.size() && initial_guesses[i].size() == D) {
      pop[i].x = initial_guesses[i];
    } else {
      for (std::size_t j = 0; j < D; ++j)
        pop[i].x[j] = box[j].lower + (box[j].upper - box[j].lower) * uniform01(rng);
    }
  }
  if (D == 0) pop.resize(1);

  auto evaluate_all = [&](const std::vector<std::vector<double>>& xs,
                          const std::vector<LazyValue>& parents) {
    std::vector<LazyValue> out(xs.size());
    const long n = static_cast<long>(xs.size());
    const int threads = bounded_threads(opt.threads, omp_get_max_threads(), n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      out[k] = objective(xs[k], parents[k]);
    }
    return out;
  };

  {
    // The first member is evaluated fully; the others only where they beat the best so far, in
    // batches of fixed size (a member that cannot beat the current best keeps the best's value
    // as its threshold, so its trials must beat that). This skips a full bisection per initial
    // member.
    const auto first = evaluate_all({pop[0].x}, {LazyValue{}});
    pop[0].take(pop[0].x, first[0]);
    std::size_t best = 0;
    std::size_t evaluated = 1;  // members evaluated (fewer than the population after a Ctrl-C)
    const auto batch = static_cast<std::size_t>(std::max(opt.init_batch, 1));
    for (std::size_t b = 1; b < pop.size() && !interrupt_requested(); b += batch) {
      const std::size_t e = std::min(pop.size(), b + batch);
      evaluated = e;
      std::vector<std::vector<double>> xs;
      for (std::size_t i = b; i < e; ++i) xs.push_back(pop[i].x);
      const LazyValue parent = pop[best].as_parent(pop[best]);
      const auto vals = evaluate_all(xs, std::vector<LazyValue>(xs.size(), parent));
      for (std::size_t i = b; i < e; ++i) pop[i].take(pop[i].x, vals[i - b]);
      for (std::size_t i = b; i < e; ++i)
        if (pop[i].ranks_before(pop[best])) best = i;
    }
    result.evaluations += static_cast<int>(evaluated);
  }

  const auto H = static_cast<std::size_t>(std::max(opt.memory_size, 1));
  std::vector<double> m_cr(H, 0.5), m_f(H, 0.5);
  std::vector<bool> cr_terminal(H, false);
  std::size_t mem_k = 0;
  std::vector<std::vector<double>> archive;

  auto best_index = [&]() {
    std::size_t b = 0;
    for (std::size_t i = 1; i < pop.size(); ++i)
      if (pop[i].ranks_before(pop[b])) b = i;
    return b;
  };
  auto by_rank = [&](std::size_t a, std::size_t b) { return pop[a].ranks_before(pop[b]); };

  int stalled = 0;  // generations without an improvement of the best above the resolution
  // Mutation draws r1 != i and r2 != i, r1: with fewer than 3 members (and an empty archive) no r2
  // exists and its draw would never end. The problem file keeps np_min >= 4.
  while (D > 0 && result.evaluations < max_nfe && pop.size() >= 3) {
    if (opt.stall_generations > 0 && stalled >= opt.stall_generations) break;
    if (interrupt_requested()) break;
    const Member best_before = pop[best_index()];
    const std::size_t np = pop.size();
    std::vector<std::size_t> order(np);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), by_rank);
    if (opt.stop_relative_spread > 0.0) {
      const double fb = pop[order.front()].f, fw = pop[order.back()].f;
      if (std::isfinite(fw) && fw - fb <= opt.stop_relative_spread * std::abs(fb)) break;
    }
    const std::size_t n_pbest = std::max<std::size_t>(
        2, static_cast<std::size_t>(std::lround(opt.p_best * static_cast<double>(np))));

    std::vector<std::vector<double>> trials(np);
    std::vector<double> cr(np), f(np);
    std::vector<LazyValue> parents(np);
    for (std::size_t i = 0; i < np; ++i) {
      const std::size_t r = pick(rng, H);
      cr[i] = cr_terminal[r] ? 0.0 : std::clamp(m_cr[r] + 0.1 * standard_normal(rng), 0.0, 1.0);
      do {
        f[i] = cauchy(rng, m_f[r], 0.1);
      } while (f[i] <= 0.0);
      f[i] = std::min(f[i], 1.0);
      const std::size_t pb = order[pick(rng, std::min(n_pbest, np))];
      std::size_t r1;
      do {
        r1 = pick(rng, np);
      } while (r1 == i);
      std::size_t r2;
      do {
        r2 = pick(rng, np + archive.size());
      } while (r2 == i || r2 == r1);
      const auto& x2 = r2 < np ? pop[r2].x : archive[r2 - np];
      const std::size_t j_rand = pick(rng, D);
      trials[i] = pop[i].x;
      for (std::size_t j = 0; j < D; ++j) {
        const double u = uniform01(rng);
        if (j != j_rand && u >= cr[i]) continue;
        double v =
            pop[i].x[j] + f[i] * (pop[pb].x[j] - pop[i].x[j]) + f[i] * (pop[r1].x[j] - x2[j]);
        // Midpoint bound repair of L-SHADE.
        if (v < box[j].lower) v = 0.5 * (box[j].lower + pop[i].x[j]);
        if (v > box[j].upper) v = 0.5 * (box[j].upper + pop[i].x[j]);
        trials[i][j] = v;
      }
      parents[i] = pop[i].as_parent(pop[order.front()]);
    }

    const auto vals = evaluate_all(trials, parents);
    result.evaluations += static_cast<int>(np);

    std::vector<double> s_cr, s_f, s_w;
    for (std::size_t i = 0; i < np; ++i) {
      double gain = 0.0;
      if (!replaces(vals[i], parents[i], pop[i], gain)) continue;
      if (gain > 0.0) {
        archive.push_back(pop[i].x);
        s_cr.push_back(cr[i]);
        s_f.push_back(f[i]);
        s_w.push_back(gain);
      }
      pop[i].take(trials[i], vals[i]);
    }
    if (!s_f.empty()) {
      const double total = std::accumulate(s_w.begin(), s_w.end(), 0.0);
      for (auto& w : s_w) w = total > 0.0 ? w / total : 1.0 / static_cast<double>(s_w.size());
      if (cr_terminal[mem_k] || *std::max_element(s_cr.begin(), s_cr.end()) == 0.0) {
        cr_terminal[mem_k] = true;
      } else {
        m_cr[mem_k] = weighted_lehmer_mean(s_cr, s_w);
      }
      m_f[mem_k] = weighted_lehmer_mean(s_f, s_w);
      mem_k = (mem_k + 1) % H;
    }

    // Linear population size reduction: drop the worst (ties: the higher index).
    const double frac = static_cast<double>(result.evaluations) / max_nfe;
    const auto np_next = static_cast<std::size_t>(std::max<long>(
        opt.np_min, std::lround(np_init + (opt.np_min - np_init) * std::min(frac, 1.0))));
    if (np_next < pop.size()) {
      std::vector<std::size_t> idx(pop.size());
      std::iota(idx.begin(), idx.end(), 0);
      std::stable_sort(idx.begin(), idx.end(), by_rank);
      idx.resize(np_next);
      std::sort(idx.begin(), idx.end());
      std::vector<Member> kept;
      for (auto k : idx) kept.push_back(pop[k]);
      pop = std::move(kept);
    }
    const auto archive_max =
        static_cast<std::size_t>(std::lround(opt.archive_rate * static_cast<double>(pop.size())));
    while (archive.size() > archive_max)
      archive.erase(archive.begin() + static_cast<long>(pick(rng, archive.size())));
    ++result.generations;
    stalled = improved(pop[best_index()], best_before, opt.stop_relative_spread) ? 0 : stalled + 1;
  }

  const std::size_t b = best_index();
  result.best_x = pop[b].x;
  result.best_value = pop[b].f;
  result.best_aux = pop[b].aux;
  return result;
}

namespace {

// A neighbour of the polish's current point in search coordinates, and the step of the current
// coordinate system that made it: `axis` and `sign` (axis -1: the pattern move).
struct Neighbour {
  std::vector<double> theta;
  int axis = -1;
  double sign = 0.0;
};

// The search coordinates and steps relative to the box widths: the polish's default system.
PolishCoordinates box_coordinates(const std::vector<ParameterSpec>& box) {
  PolishCoordinates c;
  c.to_linear = [&box](const std::vector<double>& theta, std::vector<double>& y,
                       std::vector<double>& scale) {
    y = theta;
    scale.resize(box.size());
    for (std::size_t j = 0; j < box.size(); ++j) scale[j] = box[j].upper - box[j].lower;
  };
  c.to_theta = [](const std::vector<double>& y, std::vector<double>& theta) {
    theta = y;
    return true;
  };
  return c;
}

// The point reached by taking every winning axis step of one system at once (one step per axis:
// the neighbour with the higher score where both signs won), in search coordinates; empty unless
// at least two axes won. Where the objective is nearly separable the steps' gains add up, so
// one probe moves the point along all of them instead of one axis per iteration.
std::vector<double> combined_step(const PolishCoordinates& c, const std::vector<double>& from,
                                  double h, const std::vector<Neighbour>& xs,
                                  const std::vector<PolishProbe>& probes,
                                  const std::vector<std::size_t>& winners) {
  std::vector<double> y, scale, theta;
  c.to_linear(from, y, scale);
  std::vector<double> sign(y.size(), 0.0), score(y.size(), 0.0);
  int axes = 0;
  for (std::size_t k : winners) {
    if (xs[k].axis < 0) continue;
    const auto a = static_cast<std::size_t>(xs[k].axis);
    if (sign[a] == 0.0) ++axes;
    if (sign[a] == 0.0 || probes[k].score > score[a]) {
      sign[a] = xs[k].sign;
      score[a] = probes[k].score;
    }
  }
  if (axes < 2) return {};
  for (std::size_t a = 0; a < y.size(); ++a) y[a] += sign[a] * h * scale[a];
  if (!c.to_theta(y, theta)) return {};
  return theta;
}

}  // namespace

LshadeResult compass_polish(const PolishObjective& objective, const std::vector<ParameterSpec>& box,
                            const LshadeResult& start, const PolishOptions& opt,
                            const std::vector<PolishCoordinates>& coordinates) {
  LshadeResult result = start;
  result.evaluations = 0;
  result.generations = 0;
  const std::size_t D = box.size();
  if (D == 0 || !std::isfinite(start.best_value)) return result;
  std::vector<PolishCoordinates> systems = coordinates;
  if (systems.empty()) systems.push_back(box_coordinates(box));
  const auto clamped = [&](std::vector<double> theta) {
    for (std::size_t j = 0; j < D; ++j) theta[j] = std::clamp(theta[j], box[j].lower, box[j].upper);
    return theta;
  };
  double h = opt.initial_step;
  int failures = 0;          // consecutive iterations without a better neighbour
  std::vector<double> move;  // last successful step (search coordinates)
  for (int it = 0; it < opt.max_iterations && !interrupt_requested(); ++it) {
    const PolishCoordinates& c = systems[static_cast<std::size_t>(it) % systems.size()];
    // Neighbours along the coordinates of the system and, after a successful step, the point
    // one more such step ahead (Hooke-Jeeves pattern move), clamped into the box.
    std::vector<Neighbour> xs;
    auto known = [&](const std::vector<double>& theta) {
      return theta == result.best_x || std::any_of(xs.begin(), xs.end(), [&](const Neighbour& n) {
               return n.theta == theta;
             });
    };
    auto add = [&](std::vector<double> theta, int axis, double sign) {
      theta = clamped(std::move(theta));
      if (!known(theta)) xs.push_back({std::move(theta), axis, sign});
    };
    if (!move.empty()) {
      std::vector<double> theta = result.best_x;
      for (std::size_t j = 0; j < D; ++j) theta[j] += move[j];
      add(std::move(theta), -1, 0.0);
    }
    {
      std::vector<double> y, scale, theta;
      c.to_linear(result.best_x, y, scale);
      for (std::size_t j = 0; j < y.size(); ++j)
        for (double sign : {1.0, -1.0}) {
          std::vector<double> yy = y;
          yy[j] += sign * h * scale[j];
          if (c.to_theta(yy, theta)) add(theta, static_cast<int>(j), sign);
        }
    }
    // One test of each at the level the current point must be beaten by, in parallel.
    const double level = result.best_value * (1.0 - opt.rel_tol);
    std::vector<PolishProbe> probes(xs.size());
    const long n = static_cast<long>(xs.size());
    const int threads = bounded_threads(opt.threads, omp_get_max_threads(), n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      probes[k] = objective.probe(xs[k].theta, level);
    }
    result.evaluations += static_cast<int>(xs.size());
    ++result.generations;
    std::vector<std::size_t> winners;
    for (std::size_t k = 0; k < xs.size(); ++k)
      if (probes[k].feasible) winners.push_back(k);
    std::stable_sort(winners.begin(), winners.end(), [&](std::size_t a, std::size_t b) {
      return probes[a].score > probes[b].score;
    });
    // Values for the (at most `resolve`) feasible ones with the highest scores; with the combined
    // step, it takes the last of those places and is tested first.
    auto resolve = static_cast<std::size_t>(std::max(opt.resolve, 1));
    std::vector<double> combined;
    if (opt.combine && resolve > 1) {
      combined = combined_step(c, result.best_x, h, xs, probes, winners);
      if (!combined.empty()) combined = clamped(std::move(combined));
      if (!combined.empty() && known(combined)) combined.clear();
      if (!combined.empty()) --resolve;
    }
    if (winners.size() > resolve) winners.resize(resolve);
    std::vector<std::vector<double>> candidates;
    for (std::size_t k : winners) candidates.push_back(xs[k].theta);
    if (!combined.empty()) candidates.push_back(combined);
    const LazyValue parent{result.best_value, true, result.best_aux};
    std::vector<LazyValue> vals(candidates.size());
    const long nc = static_cast<long>(candidates.size());
    const int resolve_threads = bounded_threads(opt.threads, omp_get_max_threads(), nc);
#pragma omp parallel for schedule(dynamic, 1) num_threads(resolve_threads)
    for (long i = 0; i < nc; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (k < winners.size()) {
        vals[k] = objective.resolve(candidates[k], level, probes[winners[k]], parent);
        continue;
      }
      const PolishProbe pr = objective.probe(candidates[k], level);
      if (pr.feasible) vals[k] = objective.resolve(candidates[k], level, pr, parent);
    }
    result.evaluations += combined.empty() ? 0 : 1;
    std::size_t best = candidates.size();
    for (std::size_t k = 0; k < candidates.size(); ++k)
      if (vals[k].beats && vals[k].value < result.best_value &&
          (best == candidates.size() || vals[k].value < vals[best].value))
        best = k;
    if (best < candidates.size()) {
      const auto& x = candidates[best];
      // A pattern move that wins again is doubled: far from the optimum the point then travels
      // geometrically along a direction that keeps paying instead of one step per iteration.
      const bool repeat = best < winners.size() && xs[winners[best]].axis < 0;
      move.resize(D);
      const double growth = repeat ? 2.0 : 1.0;
      for (std::size_t j = 0; j < D; ++j) move[j] = (x[j] - result.best_x[j]) * growth;
      failures = 0;
      result.best_x = x;
      result.best_value = vals[best].value;
      if (std::isfinite(vals[best].aux)) result.best_aux = vals[best].aux;
      continue;
    }
    move.clear();
    // The step shrinks once every system has failed at it in turn.
    if (++failures < static_cast<int>(systems.size())) continue;
    failures = 0;
    h *= 0.5;
    if (h < opt.min_step) break;
  }
  return result;
}

}  // namespace hale::iqc
