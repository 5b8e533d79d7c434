#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rockcal::cli {
namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string number(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

std::string escape(const std::string& t) {
  std::string out;
  for (char c : t) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

void write_svg_plot(const std::string& path, const std::vector<Series>& series,
                    const PlotOptions& o) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  const double W = 760, H = 480, L = 80, R = 230, T = 40, B = 60;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  auto tx = [&](double x) { return o.log_x ? std::log10(x) : x; };
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(tx(s.x[i]))) continue;
      xmin = std::min(xmin, tx(s.x[i]));
      xmax = std::max(xmax, tx(s.x[i]));
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (ymin > 0 && ymin < 0.5 * ymax) ymin = 0;
  if (xmax == xmin) xmax = xmin + 1;
  if (ymax == ymin) ymax = ymin + 1;
  const double pad = 0.05 * (ymax - ymin);
  ymax += pad;
  if (ymin != 0) ymin -= pad;
  auto px = [&](double x) { return L + (W - L - R) * (tx(x) - xmin) / (xmax - xmin); };
  auto py = [&](double y) { return H - B - (H - B - T) * (y - ymin) / (ymax - ymin); };
  f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n"
    << "<text x='" << L << "' y='24' font-size='15'>" << escape(o.title) << "</text>\n"
    << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='black'/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double xv = xmin + (xmax - xmin) * i / 5, yv = ymin + (ymax - ymin) * i / 5;
    const double gx = L + (W - L - R) * i / 5, gy = H - B - (H - B - T) * i / 5;
    f << "<line x1='" << gx << "' y1='" << T << "' x2='" << gx << "' y2='" << H - B
      << "' stroke='#ddd'/><text x='" << gx - 12 << "' y='" << H - B + 16 << "'>"
      << (o.log_x ? "1e" + number(xv) : number(xv)) << "</text>\n";
    f << "<line x1='" << L << "' y1='" << gy << "' x2='" << W - R << "' y2='" << gy
      << "' stroke='#ddd'/><text x='" << 8 << "' y='" << gy + 4 << "'>" << number(yv)
      << "</text>\n";
  }
  f << "<text x='" << L + (W - L - R) / 2 - 40 << "' y='" << H - 18 << "'>" << escape(o.x_label)
    << "</text>\n<text x='14' y='" << T - 8 << "'>" << escape(o.y_label) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* colour = kColours[k % 10];
    if (s.markers) {
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i]))
          f << "<circle cx='" << px(s.x[i]) << "' cy='" << py(s.y[i]) << "' r='3' fill='" << colour
            << "'/>\n";
    } else {
      f << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.6' points='";
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i])) f << px(s.x[i]) << ',' << py(s.y[i]) << ' ';
      f << "'/>\n";
    }
    const double ly = T + 14 + 18 * double(k);
    f << "<line x1='" << W - R + 12 << "' y1='" << ly - 4 << "' x2='" << W - R + 32 << "' y2='"
      << ly - 4 << "' stroke='" << colour << "' stroke-width='3'/><text x='" << W - R + 38
      << "' y='" << ly << "'>" << escape(s.label) << "</text>\n";
  }
  f << "</svg>\n";
}

}  // namespace rockcal::cli
