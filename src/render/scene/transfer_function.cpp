// Transfer function parsing, presets and the classification table.
#include "render/scene/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render/scene/paraview_colormap.h"
#include "render/scene/tf_presets.h"
#include "util/error.h"

namespace clvr {

std::array<double, 4> TransferFunction::evaluate(double value) const {
  const auto rgba = [](const std::array<double, 5>& p) { return std::array<double, 4>{p[1], p[2], p[3], p[4]}; };
  if (value <= points.front()[0]) return rgba(points.front());
  if (value >= points.back()[0]) return rgba(points.back());
  const auto it = std::upper_bound(points.begin(), points.end(), value,
                                   [](double v, const std::array<double, 5>& p) { return v < p[0]; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double w = b[0] > a[0] ? (value - a[0]) / (b[0] - a[0]) : 1.0;
  std::array<double, 4> r;
  for (int i = 0; i < 4; ++i) r[size_t(i)] = a[size_t(i) + 1] + (b[size_t(i) + 1] - a[size_t(i) + 1]) * w;
  return r;
}

TransferFunction parseTransferFunction(const std::string& text, const std::string& what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt(what, ": not valid JSON (", e.what(), ")"));
  }
  if (!j.is_object() || !j.contains("points") || !j["points"].is_array() || j["points"].empty())
    throw InputError(fmt(what, ": expected {\"points\": [[v, r, g, b, a], ...]} with at least one point"));
  TransferFunction tf;
  for (const auto& p : j["points"]) {
    if (!p.is_array() || p.size() != 5)
      throw InputError(fmt(what, ": each point must be [value, r, g, b, a]"));
    std::array<double, 5> q{};
    for (size_t i = 0; i < 5; ++i) {
      if (!p[i].is_number()) throw InputError(fmt(what, ": point entries must be numbers"));
      q[i] = p[i].get<double>();
      if (!std::isfinite(q[i])) throw InputError(fmt(what, ": point entries must be finite"));
      if (i > 0 && (q[i] < 0.0 || q[i] > 1.0))
        throw InputError(fmt(what, ": r, g, b, a must lie in [0, 1], got ", q[i]));
    }
    if (!tf.points.empty() && q[0] < tf.points.back()[0])
      throw InputError(fmt(what, ": point values must be in increasing order"));
    tf.points.push_back(q);
  }
  if (j.contains("unit_distance")) {
    if (!j["unit_distance"].is_number() || !(j["unit_distance"].get<double>() > 0.0))
      throw InputError(fmt(what, ": unit_distance must be a positive number"));
    tf.unit_distance = j["unit_distance"].get<double>();
  }
  return tf;
}

TransferFunction rescaleTransferFunction(const TransferFunction& tf, double lo, double hi) {
  TransferFunction out = tf;
  const double a = tf.lo(), span = tf.hi() - tf.lo();
  for (auto& p : out.points) {
    if (!(span > 0.0)) p[0] = lo;          // one value: nothing to stretch
    else if (p[0] == tf.hi()) p[0] = hi;   // exactly, whatever the rounding
    else p[0] = lo + (p[0] - a) * ((hi - lo) / span);
  }
  return out;
}

// A file or inline function: clvr's JSON, or a ParaView colour-map array.
static TransferFunction parseTfText(const std::string& text, const std::string& what, const std::string& name) {
  if (isParaViewColorMapText(text)) return parseParaViewColorMap(text, what, name);
  // One ParaView map on its own, outside the array the export writes.
  if (text.find("\"RGBPoints\"") != std::string::npos) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_object() && j.contains("RGBPoints")) return parseParaViewColorMap("[" + text + "]", what, name);
  }
  if (!name.empty())
    throw InputError(fmt("--tf-name '", name, "': ", what, " is not a ParaView colour-map file (a JSON array of maps)"));
  return parseTransferFunction(text, what);
}

TransferFunction loadTransferFunction(const std::string& arg, const std::string& name, const TfWindow& window,
                                      double vlo, double vhi) {
  if (auto preset = presetTransferFunction(arg, vlo, vhi, window)) {
    if (!name.empty()) throw InputError(fmt("--tf-name '", name, "': --tf ", arg, " is a preset, not a ParaView colour-map file"));
    return *preset;
  }
  TransferFunction tf;
  const size_t first = arg.find_first_not_of(" \t\n");
  if (first != std::string::npos && arg[first] == '{') {
    tf = parseTfText(arg, "--tf", name);
  } else if (first != std::string::npos && arg[first] == '[') {
    // Inline points (the Python module's list), or an inline ParaView array.
    tf = parseTfText(isParaViewColorMapText(arg) ? arg : "{\"points\": " + arg + "}", "--tf", name);
  } else {
    if (!std::filesystem::exists(arg))
      throw InputError(fmt("--tf '", arg, "': no such file, and not a preset (", presetNameList(), ")"));
    std::ifstream in(arg);
    std::stringstream s;
    s << in.rdbuf();
    if (!in) throw InputError(fmt("--tf '", arg, "': cannot read the file"));
    tf = parseTfText(s.str(), arg, name);
  }
  return window ? rescaleTransferFunction(tf, (*window)[0], (*window)[1]) : tf;
}

TransferFunction loadTransferFunction(const std::string& arg, double vlo, double vhi) {
  return loadTransferFunction(arg, "", std::nullopt, vlo, vhi);
}

namespace {

/// The table of `size` entries from lo() to hi(): premultiplied colour at
/// the opacity `alpha(a)` makes of each value's opacity a.
template <typename Alpha>
TfTable sampledTable(const TransferFunction& tf, int size, Alpha alpha) {
  TfTable t;
  t.entries.resize(size_t(size));
  const double lo = tf.lo(), hi = tf.hi();
  for (int i = 0; i < size; ++i) {
    const double v = hi > lo ? lo + (hi - lo) * double(i) / double(size - 1) : lo;
    const auto c = tf.evaluate(v);
    const double a = alpha(c[3]);
    t.entries[size_t(i)] = {float(c[0] * a), float(c[1] * a), float(c[2] * a), float(a)};
  }
  t.lo = float(lo);
  t.scale = hi > lo ? float(double(size - 1) / (hi - lo)) : 0.0f;
  t.size = size;
  t.indexOpacity();
  return t;
}

}  // namespace

TfTable buildTfTable(const TransferFunction& tf, double step, int size) {
  CLVR_CHECK(size >= 2 && !tf.points.empty() && step > 0.0);
  return sampledTable(tf, size, [&](double a) { return 1.0 - std::pow(1.0 - a, step / tf.unit_distance); });
}

TfTable buildUncorrectedTfTable(const TransferFunction& tf, int size) {
  CLVR_CHECK(size >= 2 && !tf.points.empty());
  return sampledTable(tf, size, [](double a) { return a; });
}

// Prefix counts: out[k] = number of non-zero flags among the first k.
template <typename Flag>
static std::vector<uint32_t> prefixCounts(size_t n, Flag nonzero) {
  std::vector<uint32_t> out(n + 1, 0);
  for (size_t k = 0; k < n; ++k) out[k + 1] = out[k] + (nonzero(k) ? 1u : 0u);
  return out;
}

void TfTable::indexOpacity() {
  if (!preintegrated) {
    CLVR_CHECK(entries.size() == size_t(size), entries.size(), " entries for size ", size);
    opaque_prefix = prefixCounts(entries.size(), [&](size_t k) { return entries[k].w != 0.0f; });
    between_prefix.clear();
    return;
  }
  CLVR_CHECK(opaque_at.size() == size_t(size) && size >= 2 && opaque_between.size() % size_t(size - 1) == 0);
  opaque_prefix = prefixCounts(opaque_at.size(), [&](size_t k) { return opaque_at[k] != 0; });
  between_prefix = prefixCounts(opaque_between.size(), [&](size_t k) { return opaque_between[k] != 0; });
}

bool TfTable::transparentOver(double vlo, double vhi) const {
  const int n = size;
  CLVR_CHECK(opaque_prefix.size() == size_t(n) + 1, "transparentOver on a table without indexOpacity");
  const auto index = [&](double v) {
    const double u = (v - double(lo)) * double(scale);
    return u == u ? std::clamp(u, 0.0, double(n - 1)) : 0.0;
  };
  // Entries [i0, i1]: the interpolation neighbours of every value in range.
  const int i0 = int(std::floor(index(vlo)));
  const int i1 = int(std::ceil(index(vhi)));
  if (i1 < i0) return true;  // an empty interval touches nothing
  if (opaque_prefix[size_t(i1) + 1] != opaque_prefix[size_t(i0)]) return false;
  if (!preintegrated) return true;
  // Every pair (front, back) in [i0, i1]^2 integrates only extinctions at
  // table values and midpoints inside that range: all zero, all entries zero.
  const size_t sub = opaque_between.size() / size_t(n - 1);
  return between_prefix[size_t(i1) * sub] == between_prefix[size_t(i0) * sub];
}

bool transparentOverByScan(const TfTable& t, double vlo, double vhi) {
  const int n = t.size;
  const auto index = [&](double v) {
    const double u = (v - double(t.lo)) * double(t.scale);
    return u == u ? std::clamp(u, 0.0, double(n - 1)) : 0.0;
  };
  const int i0 = int(std::floor(index(vlo)));
  const int i1 = int(std::ceil(index(vhi)));
  if (!t.preintegrated) {
    for (int i = i0; i <= i1; ++i)
      if (t.entries[size_t(i)].w != 0.0f) return false;
    return true;
  }
  for (int i = i0; i <= i1; ++i)
    if (t.opaque_at[size_t(i)]) return false;
  const size_t sub = t.opaque_between.size() / size_t(n - 1);
  for (size_t q = size_t(i0) * sub; q < size_t(i1) * sub; ++q)
    if (t.opaque_between[q]) return false;
  return true;
}

}  // namespace clvr
