// Reports with plots: DIR/index.html, self-contained apart from the figure files beside
// it, with PNG and SVG figures rendered by gnuplot (Debian's gnuplot-nox) from data files the
// report keeps in DIR/data/ (NAME.dat, and NAME.gp, the script that drew it: re-run it there with
// `gnuplot data/NAME.gp` to redraw).
//   sasmc report --db DB [--db OLDER.db ...] --out DIR     a sweep (and the nightly trend)
//   sasmc reproduce paper-sim --report DIR                  the paper's figures regenerated
#pragma once

#include <string>
#include <vector>

#include "sasmc/analysis/run/output.hpp"
#include "sasmc/core/names.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc::report {

// One figure: a data file (a header of column names, then rows of whitespace-separated cells;
// text cells are quoted) and the gnuplot commands that plot it, with @DATA@ standing for the
// data file's path. The common preamble sets the terminals, size, title, labels, grid and key.
//
// Text is UTF-8 and never gnuplot's enhanced text: the paper's symbols are written as characters
// (ξ₁, e₂, u₂ [N·m], L[Δu], eᴹ, decades as 10⁻³), so a name from a file is shown as written in
// every element (an enhanced title would read _ ^ @ & { } in a controller's name as markup, and
// escaping them for it differs between elements), and PNG, SVG and PDF show the same text.
// Unicode has no subscript f, so L[e_f] keeps its ASCII underscore.
//
// Sizes are a journal page's: one column is 3.5 in wide, two columns 7.16 in. NAME.pdf is drawn at
// that size in 8 pt DejaVu Sans (for a paper), NAME.png at 288 dpi and shown on the page at half
// that, NAME.svg at 144 px per inch (the size the page shows).
struct Figure {
  std::string name;                 // file stem: NAME.png, NAME.svg, NAME.pdf, data/NAME.dat, data/NAME.gp
  std::string title, caption;       // the caption names the scenario and the sample count
  std::string xlabel, ylabel;
  int page_columns = 2;             // 1 or 2 columns of a journal page
  double height_in = 0;             // inches; 0: 2.6 (one column) or 3.0 (two)
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string setup;                // extra gnuplot settings before the plot (ranges, styles, logscale)
  std::string plot;                 // the plot command(s)
};

std::string cell(double v);                 // a number as a data cell (NaN as "NaN")
// A text cell of a data file: double-quoted, control characters removed, '"' shown as '
// (data files are read by gnuplot as data, never as commands).
std::string text_cell(const std::string& s);
// A name as the title of a plot element or a tic label in a gnuplot command: single-quoted, shown
// as written (gp_quote, core/names.hpp) and not read as enhanced text.
std::string gp_title(const std::string& name);

// `s` as HTML text: & < > " escaped (attributes are always double-quoted), control characters other
// than newline and tab removed.
std::string html_escape(const std::string& s);

// A cell of a page's table: text (HTML-escaped when the page is written), or a link the page
// builds itself (its target a path inside the report folder, its label text). Text and markup
// never mix: a name from a store can only ever be text.
class Cell {
 public:
  Cell(const std::string& text) : html_(html_escape(text)) {}  // NOLINT: implicit, a plain cell is text
  Cell(const char* text) : Cell(std::string(text)) {}        // NOLINT
  static Cell link(const std::string& href, const std::string& label);
  const std::string& html() const noexcept { return html_; }

 private:
  struct Markup {};
  Cell(Markup, std::string html) : html_(std::move(html)) {}
  std::string html_;
};

class Page {
 public:
  // Creates DIR and DIR/data (an error names DIR if it cannot). gnuplot must be on the PATH.
  Page(std::string dir, std::string title);
  void heading(const std::string& text);
  void paragraph(const std::string& html);
  void preformatted(const std::string& text);  // HTML-escaped
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
             const std::string& caption = "");  // every cell text
  void table(const std::vector<std::string>& header, const std::vector<std::vector<Cell>>& rows,
             const std::string& caption = "");
  // Writes the data and the script, runs gnuplot (no shell between: its argv and folder are set
  // directly), and adds the figure with its caption, links to its SVG and data file. Every file is
  // written whole or not at all (AtomicFile; gnuplot renders into temporary names that are renamed
  // when it succeeds). An error names the script and gnuplot's message. Two figures of one name are
  // an error (the second would overwrite the first).
  void figure(const Figure& f);
  // Writes DIR/index.html (atomically); returns its path.
  std::string write() const;
  int figures() const noexcept { return figures_; }

 private:
  std::string dir_, title_, body_;
  int figures_ = 0;
  std::vector<std::string> names_;
};


// The sweep report: `stores` newest first (the first is tonight's; the others make the trend).
struct SweepReportOptions {
  std::vector<std::string> metrics = {"L2_e", "eM[1]", "eM[2]", "Lef[1]", "Lef[2]", "Ldu[1]", "Ldu[2]"};
  // A run chatters when max_i L[Δu_i] exceeds this [N*m] when chatter_given, else the default of
  // chatter.hpp (5 x the sweep's median plant's), as in `sasmc summary`.
  double chatter_threshold = 1.0;
  bool chatter_given = false;
  double level = 0.95;
  bool allow_different_sweeps = false;  // a trend over stores of different sweeps (refused by default)
  // --by PARAM: each metric's median (with its interval) and the divergence rate against that
  // parameter, per controller (by_parameter.hpp); --bins for a continuous one.
  std::string by;
  int bins = 5;
  // The worst samples (largest L2_e per controller) as standalone scenario files in DIR/samples/
  // (sasmc sample), linked from the page; 0: none.
  int worst_samples = 3;
};
std::string sweep_report(const std::vector<std::string>& stores, const std::string& dir, const SweepReportOptions& o);

// The reproduction report: the index bars of Figs. 1–3 (5–8 for the experiment), the payload
// estimate of Fig. 4 (10), the control input of SASMC II of Fig. 9, and Figs. 11–12 (SASMC II from a
// non-zero initial error e0). `runs` must carry their series (SimOptions::record).
struct ReproduceReport {
  std::string scenario;              // e.g. "paper-sim (section 6-4)"
  const RunSetup* setup = nullptr;
  SimOptions options;
  std::vector<NamedRun> runs;
  std::string text;                  // the command's printed output (tables, claims)
  Vec<2> e0 = Vec<2>(0.2, -0.2);     // Figs. 11–12 [rad]
};
std::string reproduce_report(const ReproduceReport& r, const std::string& dir);

// The figure's size in inches (page_columns, height_in) and the page's size for it in pixels.
double figure_width_in(const Figure& f);
double figure_height_in(const Figure& f);

// Every sample of a signal, drawable at a figure's resolution: the time range [t0, t1] (log-spaced
// with log_time, then t0 > 0) split into `bins` columns, each holding the smallest and largest of
// the samples in it (NaN for a column without one; NaN samples are skipped). With no more samples
// in range than bins, the samples themselves (lo = hi = the value, t the sample times). A line
// through the maxima and one through the minima with the band between them filled show every
// sample: a chattering signal stays a band instead of being thinned away.
struct Envelope {
  std::vector<double> t, lo, hi;
};
Envelope envelope(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1, int bins,
                  bool log_time = false);

struct EnvelopeLine {
  std::string label;                 // a name, shown as written
  const std::vector<double>* t;      // sample times
  std::vector<double> v;             // values at those times
};
struct EnvelopeAxis {
  double t0 = 0, t1 = 1;
  int bins = 1000;                   // about one per pixel column of a two-column PNG's plot area
  bool log_time = false;             // logarithmic time (t0 > 0): the transient and the whole run in one axis
  bool panels = true;                // one panel per family of names (panel_groups), else all in one
};
// A figure of envelopes (data: t, then LABEL_min, LABEL_max per line), in panels that share the
// time axis, each with its own y tics; the caption is the caller's.
Figure envelope_figure(const std::string& name, const std::string& title, const std::string& ylabel,
                       const std::vector<EnvelopeLine>& lines, const EnvelopeAxis& axis);
// Panels of names: by the leading word (up to a space or parenthesis: SASMC, SSMC, AC), in the
// order of first appearance, when that gives at most 4 panels of at most 4; else threes in order.
std::vector<std::vector<std::size_t>> panel_groups(const std::vector<std::string>& names);
// n as Unicode superscript digits (-3 -> "⁻³"); gnuplot tics for decades from lo to hi labelled
// 10⁻³ ... (labels false: the tics without labels, for a panel above another).
std::string superscript(long n);
std::string log_tics(char axis, double lo, double hi, bool labels = true);
// A round tic step (1, 2 or 5 x 10^k) giving about `target` intervals over range.
double nice_step(double range, int target);

// Time series of one run per controller (runs with their series): e₁, e₂ and u₁, u₂ against time,
// every sample (envelope_figure), one panel per controller family. Used by the reproduction report
// and, on the nominal run of the base scenario, by the sweep report. `what` names the run in the
// captions; `prefix` keeps the figure names apart.
void time_series_figures(Page& page, const std::vector<NamedRun>& runs, const std::string& what, const std::string& prefix);

}  // namespace sasmc::report
