#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sasmc/analysis/report.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::report {

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A string for a gnuplot double-quoted literal.
std::string gp_string(const std::string& s) {
  std::string q;
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return "\"" + q + "\"";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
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
  for (char c : s) q += c == '"' ? '\'' : c;
  return q + "\"";
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

Page::Page(std::string dir, std::string title) : dir_(std::move(dir)), title_(std::move(title)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_ + "/data", ec);
  if (ec) throw InputError("--out", dir_, "a directory the report can be written to (" + ec.message() + ")");
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw std::runtime_error("gnuplot is not on the PATH: the report renders its figures with gnuplot (Debian's gnuplot-nox; .ci/setup installs it)");
}

void Page::heading(const std::string& text) { body_ += "<h2>" + html_escape(text) + "</h2>\n"; }
void Page::paragraph(const std::string& html) { body_ += "<p>" + html + "</p>\n"; }
void Page::preformatted(const std::string& text) { body_ += "<pre>" + html_escape(text) + "</pre>\n"; }

void Page::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                 const std::string& caption) {
  body_ += "<table>\n";
  if (!caption.empty()) body_ += "<caption>" + html_escape(caption) + "</caption>\n";
  body_ += "<tr>";
  for (const auto& h : header) body_ += "<th>" + html_escape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& r : rows) {
    body_ += "<tr>";
    for (const auto& c : r) body_ += "<td>" + html_escape(c) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void Page::figure(const Figure& f) {
  const std::string dat = "data/" + f.name + ".dat", gp = "data/" + f.name + ".gp";
  {
    std::ofstream d(dir_ + "/" + dat);
    d << "#";
    for (const auto& c : f.columns) d << " " << c;
    d << "\n";
    for (const auto& r : f.rows) {
      for (std::size_t i = 0; i < r.size(); ++i) d << (i ? " " : "") << r[i];
      d << "\n";
    }
    if (!d) throw InputError("--out", dir_ + "/" + dat, "a writable report directory");
  }
  std::string plot = f.plot;
  for (std::size_t p = plot.find("@DATA@"); p != std::string::npos; p = plot.find("@DATA@", p + 1))
    plot.replace(p, 6, gp_string(dat));
  std::ofstream s(dir_ + "/" + gp);
  const std::string size = std::to_string(f.width) + "," + std::to_string(f.height) + (f.enhanced ? "" : " noenhanced");
  s << "# " << f.title << " (sasmc report; run from the report directory: gnuplot " << gp << ")\n"
    << "set datafile missing \"NaN\"\n"
    << "set encoding utf8\n"
    << "set title " << gp_string(f.title) << "\n"
    << "set xlabel " << gp_string(f.xlabel) << "\n"
    << "set ylabel " << gp_string(f.ylabel) << "\n"
    << "set grid\nset key outside right top\n"
    // A colour-blind-safe palette (Okabe & Ito 2008) with a distinct marker per line type, so
    // controllers stay apart in grey print too (issue 15, item 5).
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
    << "set terminal pngcairo size " << size << " font \"DejaVu Sans,10\"\n"
    << "set output " << gp_string(f.name + ".png") << "\n"
    << plot << "\n"
    << "set terminal svg size " << size << " font \"DejaVu Sans,10\"\n"
    << "set output " << gp_string(f.name + ".svg") << "\n"
    << "replot\nset output\n";
  s.close();
  const std::string log = "data/" + f.name + ".log";
  const int rc = std::system(("cd " + shell_quote(dir_) + " && gnuplot " + shell_quote(gp) + " >" + shell_quote(log) + " 2>&1").c_str());
  if (rc != 0)
    throw std::runtime_error("gnuplot failed on " + dir_ + "/" + gp + ": " + read_file(dir_ + "/" + log));
  std::filesystem::remove(dir_ + "/" + log);
  ++figures_;
  const std::string w = std::to_string(f.width), h = std::to_string(f.height);
  body_ += "<figure id=\"" + f.name + "\"><a href=\"" + f.name + ".svg\"><img src=\"" + f.name + ".png\" width=\"" + w +
           "\" height=\"" + h + "\" alt=\"" + html_escape(f.title) + "\"></a>\n<figcaption><b>Figure " +
           std::to_string(figures_) + ".</b> " + html_escape(f.caption) + " <a href=\"" + dat + "\">data</a> · <a href=\"" +
           gp + "\">gnuplot script</a> · <a href=\"" + f.name + ".svg\">SVG</a></figcaption></figure>\n";
}

std::string Page::write() const {
  const std::string path = dir_ + "/index.html";
  std::ofstream o(path);
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(title_)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
       "figure{margin:1.5em 0}figcaption{font-size:90%;max-width:760px}img{border:1px solid #ddd}"
       "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
       "caption{text-align:left;font-weight:bold;padding:4px 0}pre{background:#f6f6f6;padding:8px;overflow-x:auto;font-size:85%}"
       "</style></head><body>\n<h1>"
    << html_escape(title_) << "</h1>\n"
    << body_ << "<hr><p>Written by sasmc; figures rendered with gnuplot from the files in data/.</p>\n</body></html>\n";
  if (!o) throw InputError("--out", path, "a writable report directory");
  return path;
}

}  // namespace sasmc::report
