// sasmc estimate SWEEP --db DB: the probability that a sample fails (estimate.hpp), and the text of
// the estimate.
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/sweep/estimate.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

namespace {

struct Options {
  std::string sweep_file, method = "monte_carlo", sprt;
  EstimateOptions o;
};

void print_estimate(const std::string& sweep_file, const Sweep& s, const EstimateOptions& o, const EstimateResult& r,
                    std::ostream& out) {
  out.precision(4);
  out << "estimate " << sweep_file << " -> " << o.db_path << " (" << r.method << ")\n  failure: "
      << (s.failure_all ? "all" : "any") << " of";
  for (std::size_t k = 0; k < s.failures.size(); ++k) out << (k ? "; " : " ") << s.failures[k].text;
  if (r.reported()) {
    out << "\n  p = " << r.p << ", " << static_cast<int>(std::lround(100 * o.confidence)) << " % interval [" << r.lo << ", "
        << r.hi << "], CoV " << (std::isfinite(r.cov) ? r.cov : std::numeric_limits<double>::infinity());
  } else {
    out << "\n  no estimate (" << r.status << ")";
  }
  if (r.method == "cross_entropy" && r.status != "not_reached" && r.status != "flat")
    out << (r.reported() ? ", " : ": ") << "effective sample size " << r.ess << ", largest weight's share " << r.max_weight_share;
  out << "\n  points " << r.points << ", simulations " << r.simulations
      << (failure_on_parameters_only(s) ? " (the failure is on parameters alone: nothing to simulate)" : "")
      << ", failed points " << r.failures << "\n";
  if (!r.thresholds.empty()) {
    out << "  " << (r.method == "subset" ? "level thresholds b (replicate 0)" : "elite thresholds") << ":";
    for (double b : r.thresholds) out << " " << b;
    out << "\n";
  }
  if (r.method == "subset") {
    if (!r.replicate_p.empty()) {
      out << "  replicates (" << r.replicate_p.size() << "):";
      for (double v : r.replicate_p) out << " " << v;
      out << "\n";
    }
    out << "  acceptance per level:";
    for (double a : r.acceptance) out << " " << a;
    out << "\n  proposal scale lambda per level:";
    for (double a : r.spread) out << " " << a;
    out << "\n";
  }
  if (r.method == "cross_entropy" && !r.density.empty()) {
    out << "  fitted density: " << r.defensive << " nominal";
    for (const auto& c : r.density) {
      out << " + " << (1.0 - r.defensive) * c.weight << " N(";
      bool any = false;
      for (std::size_t j = 0; j < c.mean.size(); ++j)
        if (c.mean[j] != 0.0 || c.sd[j] != 1.0) {
          out << (any ? "; " : "") << "axis " << j << ": " << c.mean[j] << ", " << c.sd[j];
          any = true;
        }
      out << (any ? "" : "nominal") << ")";
    }
    out << " (standard normal space; axes not named are N(0, 1))\n";
  }
  if (!r.decision.empty()) out << "  SPRT (p0 " << o.p0 << ", p1 " << o.p1 << "): " << r.decision << "\n";
  out << "  stopped: " << r.stop << "\n";
}

// 0 an estimate; 1 none (not reached, flat or degenerate weights: the text says what to do instead).
int run(Options& p) {
  EstimateOptions& o = p.o;
  o.method = parse_estimate_method("--method", p.method);
  if (!p.sprt.empty()) parse_sprt(p.sprt, o);
  if (!(o.confidence > 0 && o.confidence < 1)) throw InputError("--confidence", format_value(o.confidence), "a level in (0, 1)");
  const Sweep s = load_sweep(p.sweep_file);
  const EstimateResult r = estimate(s, o, std::cerr);
  print_estimate(p.sweep_file, s, o, r, std::cout);
  return r.reported() ? exit_ok : exit_failed;
}

}  // namespace

Action setup_estimate(CLI::App& est) {
  auto p = std::make_shared<Options>();
  EstimateOptions& o = p->o;
  est.add_option("sweep", p->sweep_file, "Sweep file (TOML) with [[failure]] or [limits]")->required();
  est.add_option("--db", o.db_path, "Results store for the points (SQLite) to create, or to continue with --resume")->required();
  est.add_option("--method", p->method, "monte_carlo (mc), subset or cross_entropy (ce)")->capture_default_str();
  est.add_option("--budget", o.budget, "monte_carlo: most points to evaluate (0: the sweep's samples)")->capture_default_str();
  est.add_option("--rel-precision", o.rel_precision,
                 "monte_carlo: stop when the Clopper-Pearson half-width is below this fraction of the estimate")->capture_default_str();
  est.add_option("--sprt", p->sprt, "monte_carlo: Wald's test of p <= p0 against p >= p1: p0,p1,alpha,beta");
  est.add_option("--batch", o.batch, "monte_carlo: points between stopping decisions")->capture_default_str();
  est.add_option("--level-size", o.level_size, "subset: points per level of each replicate (0: 300); cross_entropy: per iteration (0: 500)")
      ->capture_default_str();
  est.add_option("--replicates", o.replicates, "subset: independent runs, their spread the interval (0: 4)")->capture_default_str();
  est.add_option("--ce-components", o.ce_components, "cross_entropy: Gaussians of the density, 2+ for several failure regions (0: 1)")
      ->capture_default_str();
  est.add_option("--ce-defensive", o.ce_defensive, "cross_entropy: the nominal density's share of the mixture (0: 0.1)")
      ->capture_default_str();
  est.add_option("--p-level", o.p_level, "subset: conditional probability per level; cross_entropy: elite fraction")
      ->capture_default_str();
  est.add_option("--max-levels", o.max_levels, "subset, cross_entropy: most levels or iterations")->capture_default_str();
  est.add_option("--confidence", o.confidence, "Level of the interval")->capture_default_str();
  est.add_flag("--resume", o.resume, "Continue the estimate in --db (same sweep file, method and options)");
  est.add_option("--threads", o.threads, "Worker threads (0: all cores)")->capture_default_str();
  est.add_flag("--quiet", o.quiet, "No progress on stderr");
  return [p] { return run(*p); };
}

}  // namespace sasmc::cli
