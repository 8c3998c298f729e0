#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sasmc/analysis/report/report.hpp"
#include "sasmc/core/atomic_file.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/names.hpp"

extern char** environ;

namespace sasmc::report {

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The gnuplot executable on the PATH, or "" (no shell asked).
std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    const auto colon = p.find(':', start);
    const std::string dir = p.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    const std::string exe = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
    if (::access(exe.c_str(), X_OK) == 0) return exe;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return "";
}

// Runs `gnuplot SCRIPT` in `dir` with its output in `log` (paths relative to dir); no shell, so no
// name in a path is ever read as shell syntax. Returns gnuplot's exit status (-1: not started).
int run_gnuplot(const std::string& exe, const std::string& dir, const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t fa;
  if (posix_spawn_file_actions_init(&fa) != 0) return -1;
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::string a0 = exe, a1 = script;
  char* argv[] = {a0.data(), a1.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string cell(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string text_cell(const std::string& s) {
  std::string q = "\"";
  for (char c : strip_control(s)) q += c == '"' ? '\'' : c;
  return q + "\"";
}

std::string gp_title(const std::string& name) { return gp_quote(name) + " noenhanced"; }

double figure_width_in(const Figure& f) {
  if (f.page_columns != 1 && f.page_columns != 2)
    throw std::logic_error("figure \"" + show_escaped(f.name) + "\": page_columns must be 1 or 2");
  return f.page_columns == 1 ? 3.5 : 7.16;
}
double figure_height_in(const Figure& f) {
  if (f.height_in > 0) return f.height_in;
  return f.page_columns == 1 ? 2.6 : 3.0;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\n': case '\t': o += c; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) o += c;
    }
  }
  return o;
}

Cell Cell::link(const std::string& href, const std::string& label) {
  // The target is a path the page made (inside the report folder): refused if it could leave it or
  // carry markup.
  if (href.empty() || href.front() == '/' || href.find("..") != std::string::npos ||
      href.find_first_of("\"'<>&\\: ") != std::string::npos || control_char_at(href) != std::string::npos)
    throw std::logic_error("report link target \"" + show_escaped(href) + "\" is not a plain relative path");
  return Cell(Markup{}, "<a href=\"" + href + "\">" + html_escape(label) + "</a>");
}

Page::Page(std::string dir, std::string title) : dir_(std::move(dir)), title_(std::move(title)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_ + "/data", ec);
  if (ec) throw InputError("--out", dir_, "a directory the report can be written to (" + ec.message() + ")");
  if (find_gnuplot().empty())
    throw std::runtime_error("gnuplot is not on the PATH: the report renders its figures with gnuplot (Debian's gnuplot-nox; .ci/setup installs it)");
}

void Page::heading(const std::string& text) { body_ += "<h2>" + html_escape(text) + "</h2>\n"; }
void Page::paragraph(const std::string& html) { body_ += "<p>" + html + "</p>\n"; }
void Page::preformatted(const std::string& text) { body_ += "<pre>" + html_escape(text) + "</pre>\n"; }

void Page::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                 const std::string& caption) {
  std::vector<std::vector<Cell>> cells;
  cells.reserve(rows.size());
  for (const auto& r : rows) cells.emplace_back(r.begin(), r.end());
  table(header, cells, caption);
}

void Page::table(const std::vector<std::string>& header, const std::vector<std::vector<Cell>>& rows,
                 const std::string& caption) {
  body_ += "<table>\n";
  if (!caption.empty()) body_ += "<caption>" + html_escape(caption) + "</caption>\n";
  body_ += "<tr>";
  for (const auto& h : header) body_ += "<th>" + html_escape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& r : rows) {
    body_ += "<tr>";
    for (const auto& c : r) body_ += "<td>" + c.html() + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

namespace {

// The figure's gnuplot script, its output files named `png`, `svg` and `pdf`. Every text from outside
// the code (titles and labels may hold names) is single-quoted (gp_quote) and comment lines lose
// their control characters, so nothing in a name is read as a command; no text is enhanced
// (report.hpp). The plot is written once per terminal (not `replot`, which repeats only the last
// panel of a multiplot).
std::string script(const Figure& f, const std::string& gp, const std::string& png, const std::string& svg,
                   const std::string& pdf, const std::string& plot) {
  std::ostringstream s;
  const double w = figure_width_in(f), h = figure_height_in(f);
  auto px = [](double inches, double per_inch) { return std::to_string(static_cast<long>(std::lround(inches * per_inch))); };
  char in[64];
  std::snprintf(in, sizeof in, "%.2fin,%.2fin", w, h);
  s << "# " << strip_control(f.title) << " (sasmc report; run from the report directory: gnuplot " << gp << ")\n"
    << "set datafile missing \"NaN\"\n"
    << "set encoding utf8\n"
    << "set termoption noenhanced\n"
    << "set title " << gp_quote(f.title) << "\n"
    << "set xlabel " << gp_quote(f.xlabel) << "\n"
    << "set ylabel " << gp_quote(f.ylabel) << "\n"
    << "set grid\nset key outside right top\n"
    // A colour-blind-safe palette (Okabe & Ito 2008) with a distinct marker per line type, so
    // controllers stay apart in grey print too.
    << "set linetype 1 lc rgb \"#0072B2\" lw 1.5 pt 7\n"
    << "set linetype 2 lc rgb \"#D55E00\" lw 1.5 pt 5\n"
    << "set linetype 3 lc rgb \"#009E73\" lw 1.5 pt 9\n"
    << "set linetype 4 lc rgb \"#CC79A7\" lw 1.5 pt 11\n"
    << "set linetype 5 lc rgb \"#E69F00\" lw 1.5 pt 13\n"
    << "set linetype 6 lc rgb \"#56B4E9\" lw 1.5 pt 3\n"
    << "set linetype 7 lc rgb \"#000000\" lw 1.5 pt 1\n"
    << "set linetype 8 lc rgb \"#F0E442\" lw 1.5 pt 2\n"
    << "set linetype cycle 8\n"
    << f.setup << "\n"
    // The PNG is exactly twice the size the page shows (the SVG's), whatever the rounding.
    << "set terminal pngcairo size " << 2 * std::lround(w * 144) << "," << 2 * std::lround(h * 144)
    << " font \"DejaVu Sans,8\" fontscale 4 linewidth 4 noenhanced\n"
    << "set output " << gp_quote(png) << "\n" << plot << "\n"
    << "set terminal svg size " << px(w, 144) << "," << px(h, 144) << " font \"DejaVu Sans,16\" linewidth 2 noenhanced\n"
    << "set output " << gp_quote(svg) << "\n" << plot << "\n"
    << "set terminal pdfcairo size " << in << " font \"DejaVu Sans,8\" noenhanced\n"
    << "set output " << gp_quote(pdf) << "\n" << plot << "\n"
    << "set output\n";
  return s.str();
}

}  // namespace

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
void Page::figure(const Figure& f) {
  if (f.name.empty() || f.name != file_stem(f.name))
    throw std::logic_error("figure name \"" + show_escaped(f.name) + "\" is not a file stem");
  for (const auto& n : names_)
    if (n == f.name) throw std::logic_error("two figures named \"" + f.name + "\" in one report");
  names_.push_back(f.name);
  const std::string dat = "data/" + f.name + ".dat", gp = "data/" + f.name + ".gp";
  {
    std::string d = "#";
    for (const auto& c : f.columns) d += " " + strip_control(c);
    d += "\n";
    for (const auto& r : f.rows) {
      for (std::size_t i = 0; i < r.size(); ++i) (d += (i ? " " : "")) += r[i];
      d += "\n";
    }
    write_file_atomic(dir_ + "/" + dat, d, "--out");
  }
  std::string plot = f.plot;
  for (std::size_t p = plot.find("@DATA@"); p != std::string::npos; p = plot.find("@DATA@", p + 1))
    plot.replace(p, 6, gp_quote(dat));
  write_file_atomic(dir_ + "/" + gp, script(f, gp, f.name + ".png", f.name + ".svg", f.name + ".pdf", plot), "--out");
  // gnuplot renders into temporary names (a script of its own, removed after), renamed when it has
  // succeeded: a failed or killed render leaves no half-drawn figure under the figure's name.
  const std::string tag = ".partial-" + std::to_string(::getpid());
  const std::string png_tmp = f.name + tag + ".png", svg_tmp = f.name + tag + ".svg", pdf_tmp = f.name + tag + ".pdf";
  const std::string gp_tmp = gp + tag;
  const std::string log = "data/" + f.name + tag + ".log";
  write_file_atomic(dir_ + "/" + gp_tmp, script(f, gp, png_tmp, svg_tmp, pdf_tmp, plot), "--out");
  const int rc = run_gnuplot(find_gnuplot(), dir_, gp_tmp, log);
  std::error_code ec;
  std::filesystem::remove(dir_ + "/" + gp_tmp, ec);
  if (rc != 0) {
    const std::string why = read_file(dir_ + "/" + log);
    for (const auto& t : {log, png_tmp, svg_tmp, pdf_tmp}) std::filesystem::remove(dir_ + "/" + t, ec);
    throw std::runtime_error("gnuplot failed on " + dir_ + "/" + gp + ": " + (rc < 0 ? std::string("could not be started") : why));
  }
  std::filesystem::remove(dir_ + "/" + log, ec);
  for (const auto& [from, to] :
       {std::pair{png_tmp, f.name + ".png"}, std::pair{svg_tmp, f.name + ".svg"}, std::pair{pdf_tmp, f.name + ".pdf"}}) {
    std::filesystem::rename(dir_ + "/" + from, dir_ + "/" + to, ec);
    if (ec) throw InputError("--out", dir_ + "/" + to, "a writable report directory (" + ec.message() + ")");
  }
  (void)fsync_dir(dir_);
  ++figures_;
  const std::string w = std::to_string(std::lround(figure_width_in(f) * 144)), h = std::to_string(std::lround(figure_height_in(f) * 144));
  body_ += "<figure id=\"" + f.name + "\"><a href=\"" + f.name + ".svg\"><img src=\"" + f.name + ".png\" width=\"" + w +
           "\" height=\"" + h + "\" alt=\"" + html_escape(f.title) + "\"></a>\n<figcaption><b>Figure " +
           std::to_string(figures_) + ".</b> " + html_escape(f.caption) + " <a href=\"" + dat + "\">data</a> · <a href=\"" +
           gp + "\">gnuplot script</a> · <a href=\"" + f.name + ".svg\">SVG</a> · <a href=\"" + f.name +
           ".pdf\">PDF</a></figcaption></figure>\n";
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

std::string Page::write() const {
  const std::string path = dir_ + "/index.html";
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(title_)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
       "figure{margin:1.5em 0}figcaption{font-size:90%;max-width:1031px}img{border:1px solid #ddd;max-width:100%;height:auto}"
       "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
       "caption{text-align:left;font-weight:bold;padding:4px 0}pre{background:#f6f6f6;padding:8px;overflow-x:auto;font-size:85%}"
       "</style></head><body>\n<h1>"
    << html_escape(title_) << "</h1>\n"
    << body_ << "<hr><p>Written by sasmc; figures rendered with gnuplot from the files in data/.</p>\n</body></html>\n";
  write_file_atomic(path, o.str(), "--out");
  return path;
}

}  // namespace sasmc::report
