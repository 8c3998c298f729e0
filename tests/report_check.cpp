// Validates a report directory: every link and image of index.html resolves to a file in the
// directory; every <img> is a valid PNG of twice the width and height its tag states (drawn at
// 288 dpi, shown at 144) and not blank (pixel variance); its SVG twin (NAME.svg) is an SVG of the
// stated size with drawing elements, its PDF twin (NAME.pdf) a complete PDF; at least
// --min-figures figures. Prints each problem and exits 1 when there is one.
//   report_check DIR [--min-figures N]
//   report_check --screenshot FILE.png     a browser's screenshot of a page: a PNG, not blank
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int problems = 0;
void problem(const std::string& what) {
  std::printf("PROBLEM: %s\n", what.c_str());
  ++problems;
}

// Width, height and the grey-level variance of a PNG; false when it is not a readable PNG.
bool read_png(const std::string& path, unsigned& w, unsigned& h, double& variance) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) return false;
  img.format = PNG_FORMAT_GRAY;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) return false;
  w = img.width;
  h = img.height;
  double s = 0, s2 = 0;
  for (unsigned char c : px) {
    s += c;
    s2 += static_cast<double>(c) * c;
  }
  const double n = static_cast<double>(px.size());
  variance = s2 / n - (s / n) * (s / n);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: report_check DIR [--min-figures N]\n");
    return 2;
  }
  if (std::string(argv[1]) == "--screenshot" && argc == 3) {
    unsigned w = 0, h = 0;
    double var = 0;
    if (!read_png(argv[2], w, h, var)) problem(std::string(argv[2]) + " is not a readable PNG");
    else if (var < 50.0) problem(std::string(argv[2]) + " is blank (grey-level variance " + std::to_string(var) + ")");
    std::printf("screenshot %s: %ux%u, variance %.1f, %d problem(s)\n", argv[2], w, h, var, problems);
    return problems ? 1 : 0;
  }
  const std::string dir = argv[1];
  int min_figures = 1;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--min-figures") min_figures = std::atoi(argv[i + 1]);
  const std::string html = slurp(dir + "/index.html");
  if (html.empty()) {
    problem(dir + "/index.html is missing or empty");
    return 1;
  }
  if (html.find("</html>") == std::string::npos) problem("index.html is not complete (no </html>)");
  // Links and images resolve.
  const std::regex link("(?:href|src)=\"([^\"]+)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    ++links;
    if (target.find("://") != std::string::npos) {
      problem("external link " + target + " (the report must be self-contained)");
      continue;
    }
    if (!std::filesystem::is_regular_file(dir + "/" + target)) problem("link " + target + " does not resolve");
  }
  // Images: PNG of the stated size, not blank; the SVG twin.
  const std::regex img("<img src=\"([^\"]+)\\.png\" width=\"([0-9]+)\" height=\"([0-9]+)\"");
  int figures = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator(); ++it) {
    const std::string stem = (*it)[1];
    const unsigned W = static_cast<unsigned>(std::stoul((*it)[2])), H = static_cast<unsigned>(std::stoul((*it)[3]));
    ++figures;
    unsigned w = 0, h = 0;
    double var = 0;
    if (!read_png(dir + "/" + stem + ".png", w, h, var)) {
      problem(stem + ".png is not a readable PNG");
    } else {
      if (w != 2 * W || h != 2 * H)
        problem(stem + ".png is " + std::to_string(w) + "x" + std::to_string(h) + ", twice what the page states is " +
                std::to_string(2 * W) + "x" + std::to_string(2 * H));
      if (var < 50.0) problem(stem + ".png is blank (grey-level variance " + std::to_string(var) + ")");
    }
    const std::string svg = slurp(dir + "/" + stem + ".svg");
    const std::regex size("<svg[^>]*width=\"([0-9]+)\"[^>]*height=\"([0-9]+)\"");
    std::smatch m;
    if (svg.empty() || !std::regex_search(svg, m, size)) {
      problem(stem + ".svg is missing or not an SVG with a size");
    } else {
      if (std::stoul(m[1]) != W || std::stoul(m[2]) != H)
        problem(stem + ".svg is " + std::string(m[1]) + "x" + std::string(m[2]) + ", the page states " + std::to_string(W) + "x" +
                std::to_string(H));
      std::size_t drawn = 0;
      for (const char* el : {"<path", "<polyline", "<rect", "<polygon"})
        for (std::size_t p = svg.find(el); p != std::string::npos; p = svg.find(el, p + 1)) ++drawn;
      if (drawn < 5) problem(stem + ".svg has " + std::to_string(drawn) + " drawing elements (blank?)");
      if (svg.find("</svg>") == std::string::npos) problem(stem + ".svg is truncated (no </svg>)");
    }
    const std::string pdf = slurp(dir + "/" + stem + ".pdf");
    if (pdf.rfind("%PDF-", 0) != 0 || pdf.find("%%EOF") == std::string::npos)
      problem(stem + ".pdf is missing or not a complete PDF");
  }
  if (figures < min_figures) problem("index.html has " + std::to_string(figures) + " figures, expected at least " + std::to_string(min_figures));
  std::printf("report_check %s: %d figures, %d links, %d problem(s)\n", dir.c_str(), figures, links, problems);
  return problems ? 1 : 0;
}
