// ParaView colour maps (paraview_colormap.h) into control points: every
// RGB and opacity node of the entry, plus samples inside the segments that
// are not straight lines in RGB (another colour space, or an opacity
// segment with a midpoint or sharpness of its own).
#include "render/scene/paraview_colormap.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <nlohmann/json.hpp>

#include "render/scene/color_space.h"
#include "util/error.h"

namespace clvr {
namespace {

using nlohmann::json;

/// Samples inside a segment that is curved in RGB.
constexpr int kSegmentSamples = 32;

struct ColorNode {
  double x;
  Rgb c;
};
struct OpacityNode {
  double x, a, mid, sharp;
};

ColorSpace parseSpace(const json& e, const std::string& where) {
  if (!e.contains("ColorSpace")) return ColorSpace::RgbLinear;
  const json& s = e["ColorSpace"];
  const std::string v = s.is_string() ? s.get<std::string>() : s.dump();
  if (v == "RGB") return ColorSpace::RgbLinear;
  if (v == "HSV") return ColorSpace::Hsv;
  if (v == "Lab" || v == "CIELAB" || v == "Lab/CIEDE2000") return ColorSpace::Lab;
  if (v == "Diverging") return ColorSpace::Diverging;
  if (v == "Step") return ColorSpace::Step;
  throw InputError(fmt(where, ": ColorSpace '", v, "' (expected RGB, HSV, Lab, Lab/CIEDE2000, Diverging or Step)"));
}

/// A flat array of groups of `n` numbers, the first of each non-decreasing.
std::vector<std::vector<double>> groups(const json& a, size_t n, const std::string& where, const char* field,
                                        const char* layout) {
  if (!a.is_array() || a.empty() || a.size() % n != 0)
    throw InputError(fmt(where, ": ", field, " must be a flat list ", layout, " (a multiple of ", n, " numbers)"));
  std::vector<std::vector<double>> out;
  for (size_t i = 0; i < a.size(); i += n) {
    std::vector<double> g;
    for (size_t k = 0; k < n; ++k) {
      if (!a[i + k].is_number() || !std::isfinite(a[i + k].get<double>()))
        throw InputError(fmt(where, ": ", field, " entry ", i + k, " is ", a[i + k].dump(), " (expected a finite number)"));
      g.push_back(a[i + k].get<double>());
      if (k > 0 && (g[k] < 0.0 || g[k] > 1.0))
        throw InputError(fmt(where, ": ", field, " entry ", i + k, " is ", g[k], " (expected a value in [0, 1])"));
    }
    if (!out.empty() && g[0] < out.back()[0])
      throw InputError(fmt(where, ": ", field, " positions must not decrease (", g[0], " after ", out.back()[0], ")"));
    out.push_back(std::move(g));
  }
  return out;
}

// vtkPiecewiseFunction's value between two nodes: the midpoint moves where
// the value is halfway, the sharpness bends linear (0) towards a step (1).
double opacityBetween(const OpacityNode& n1, const OpacityNode& n2, double x) {
  double t = n2.x > n1.x ? (x - n1.x) / (n2.x - n1.x) : 1.0;
  t = t < n1.mid ? 0.5 * t / n1.mid : 0.5 + 0.5 * (t - n1.mid) / (1.0 - n1.mid);
  if (n1.sharp > 0.99) return t < 0.5 ? n1.a : n2.a;
  if (n1.sharp < 0.01) return (1.0 - t) * n1.a + t * n2.a;
  if (t < 0.5) t = 0.5 * std::pow(t * 2.0, 1.0 + 10.0 * n1.sharp);
  else if (t > 0.5) t = 1.0 - 0.5 * std::pow((1.0 - t) * 2.0, 1.0 + 10.0 * n1.sharp);
  const double tt = t * t, ttt = tt * t;
  const double h1 = 2 * ttt - 3 * tt + 1, h2 = -2 * ttt + 3 * tt, h3 = ttt - 2 * tt + t, h4 = ttt - tt;
  const double slope = (1.0 - n1.sharp) * (n2.a - n1.a);
  const double v = h1 * n1.a + h2 * n2.a + h3 * slope + h4 * slope;
  return std::clamp(v, std::min(n1.a, n2.a), std::max(n1.a, n2.a));
}

template <typename Node>
size_t segmentOf(const std::vector<Node>& n, double x) {
  const auto it = std::upper_bound(n.begin(), n.end(), x, [](double v, const Node& p) { return v < p.x; });
  return size_t(it - n.begin()) - 1;  // callers have n.front().x <= x < n.back().x
}

double opacityAt(const std::vector<OpacityNode>& o, double x) {
  if (x <= o.front().x) return o.front().a;
  if (x >= o.back().x) return o.back().a;
  const size_t i = segmentOf(o, x);
  return opacityBetween(o[i], o[i + 1], x);
}

// `left`: at a Step's jump, the colour before it.
Rgb colorAt(ColorSpace space, const std::vector<ColorNode>& c, double x, bool left) {
  if (x <= c.front().x) return c.front().c;
  if (x >= c.back().x) return c.back().c;
  const size_t i = segmentOf(c, x);
  const double t = (x - c[i].x) / (c[i + 1].x - c[i].x);
  if (space == ColorSpace::Step && left && t == 0.5) return c[i].c;
  return interpolateColor(space, c[i].c, c[i + 1].c, t);
}

const json& selectEntry(const json& all, const std::string& what, const std::string& name) {
  std::vector<std::string> names;
  for (const json& e : all)
    if (e.contains("Name") && e["Name"].is_string()) names.push_back(e["Name"].get<std::string>());
  std::string list;
  for (size_t i = 0; i < names.size() && i < 40; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 40) list += fmt(", ... (", names.size(), " in all)");
  if (name.empty()) {
    if (all.size() == 1) return all[0];
    throw InputError(fmt(what, ": holds ", all.size(), " colour maps; pick one with --tf-name (", list, ")"));
  }
  for (const json& e : all)
    if (e.contains("Name") && e["Name"] == name) return e;
  throw InputError(fmt("--tf-name '", name, "': no such colour map in ", what, " (", list, ")"));
}

}  // namespace

bool isParaViewColorMapText(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '[') return false;
  const size_t next = text.find_first_not_of(" \t\r\n", first + 1);
  return next != std::string::npos && text[next] == '{';
}

TransferFunction parseParaViewColorMap(const std::string& text, const std::string& what, const std::string& name) {
  json all;
  try {
    all = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(fmt(what, ": not valid JSON (", e.what(), ")"));
  }
  if (!all.is_array() || all.empty() || !std::all_of(all.begin(), all.end(), [](const json& e) { return e.is_object(); }))
    throw InputError(fmt(what, ": expected ParaView colour maps, [{\"Name\": ..., \"RGBPoints\": [x, r, g, b, ...]}, ...]"));
  const json& e = selectEntry(all, what, name);
  const std::string where =
      fmt(what, ": colour map '", e.contains("Name") && e["Name"].is_string() ? e["Name"].get<std::string>() : "", "'");
  if (!e.contains("RGBPoints"))
    throw InputError(fmt(where, " has no RGBPoints (expected [x, r, g, b, ...]; indexed colour maps are not volume maps)"));
  const ColorSpace space = parseSpace(e, where);
  std::vector<ColorNode> colors;
  for (const auto& g : groups(e["RGBPoints"], 4, where, "RGBPoints", "[x, r, g, b, ...]"))
    colors.push_back({g[0], {g[1], g[2], g[3]}});
  std::vector<OpacityNode> opacity;
  if (e.contains("Points")) {
    for (const auto& g : groups(e["Points"], 4, where, "Points", "[x, opacity, midpoint, sharpness, ...]"))
      opacity.push_back({g[0], g[1], g[2], g[3]});
  } else {
    // ParaView's default opacity for a volume: 0 at the low end to 1 at the high end.
    opacity = {{colors.front().x, 0.0, 0.5, 0.0}, {colors.back().x, 1.0, 0.5, 0.0}};
  }
  // The positions where the transfer function gets a control point: every
  // node, and samples inside the curved segments. (x, 0) is a Step jump's
  // left colour, (x, 1) the colour at x otherwise.
  std::vector<std::pair<double, int>> at;
  for (size_t i = 0; i < colors.size(); ++i) {
    at.push_back({colors[i].x, 1});
    if (i + 1 == colors.size() || !(colors[i + 1].x > colors[i].x)) continue;
    const double x0 = colors[i].x, x1 = colors[i + 1].x;
    if (space == ColorSpace::Step) at.insert(at.end(), {{x0 + 0.5 * (x1 - x0), 0}, {x0 + 0.5 * (x1 - x0), 1}});
    if (space != ColorSpace::RgbLinear && space != ColorSpace::Step)
      for (int k = 1; k < kSegmentSamples; ++k) at.push_back({x0 + (x1 - x0) * k / kSegmentSamples, 1});
  }
  for (size_t i = 0; i < opacity.size(); ++i) {
    at.push_back({opacity[i].x, 1});
    const bool linear = opacity[i].mid == 0.5 && opacity[i].sharp == 0.0;
    if (i + 1 == opacity.size() || linear || !(opacity[i + 1].x > opacity[i].x)) continue;
    const double x0 = opacity[i].x, x1 = opacity[i + 1].x;
    for (int k = 1; k < kSegmentSamples; ++k) at.push_back({x0 + (x1 - x0) * k / kSegmentSamples, 1});
  }
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  TransferFunction tf;
  for (const auto& [x, side] : at) {
    const Rgb c = colorAt(space, colors, x, side == 0);
    tf.points.push_back({x, c[0], c[1], c[2], opacityAt(opacity, x)});
  }
  return tf;
}

}  // namespace clvr
