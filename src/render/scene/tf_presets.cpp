// The preset tables. viridis, inferno and cool-warm are matplotlib's maps
// (viridis and inferno: van der Walt and Smith, CC0; coolwarm: Moreland's
// diverging map) reduced to the fewest of their 256 entries whose
// piecewise-linear interpolation stays within 0.75/255 of every entry
// (chosen greedily; tests/render/tf_presets_test.cpp checks entries between
// the knots against matplotlib's values).
#include "render/scene/tf_presets.h"

#include <array>

namespace clvr {
namespace {

struct Knot {
  int entry;  ///< index into the map's 256 entries
  double r, g, b;
};

// viridis: 19 of matplotlib's 256 entries, as {entry, r, g, b} (entry i sits at i / 255).
const Knot kViridis[] = {
    {0, 0.267004, 0.004874, 0.329415}, {17, 0.282656, 0.100196, 0.422160}, {32, 0.278826, 0.175490, 0.483397},
    {47, 0.260571, 0.246922, 0.522828}, {66, 0.225863, 0.330805, 0.547314}, {100, 0.166617, 0.463708, 0.558119},
    {129, 0.126453, 0.570633, 0.549841}, {143, 0.120081, 0.622161, 0.534946}, {153, 0.134692, 0.658636, 0.517649},
    {163, 0.170948, 0.694384, 0.493803}, {174, 0.232815, 0.732247, 0.459277}, {188, 0.335885, 0.777018, 0.402049},
    {204, 0.477504, 0.821444, 0.318195}, {226, 0.699415, 0.867117, 0.175971}, {236, 0.804182, 0.882046, 0.114965},
    {242, 0.866013, 0.889868, 0.095953}, {247, 0.916242, 0.896091, 0.100717}, {253, 0.974417, 0.903590, 0.130215},
    {255, 0.993248, 0.906157, 0.143936},
};
// inferno: 25 of matplotlib's 256 entries, as {entry, r, g, b} (entry i sits at i / 255).
const Knot kInferno[] = {
    {0, 0.001462, 0.000466, 0.013866}, {5, 0.007676, 0.006136, 0.046836}, {14, 0.033385, 0.023702, 0.123397},
    {27, 0.098702, 0.046402, 0.243904}, {37, 0.162689, 0.043554, 0.333277}, {44, 0.211095, 0.037030, 0.378563},
    {53, 0.271347, 0.040922, 0.411976}, {65, 0.347771, 0.064616, 0.430217}, {82, 0.453651, 0.103848, 0.430498},
    {100, 0.565854, 0.143567, 0.408258}, {118, 0.676638, 0.186807, 0.363849}, {138, 0.791293, 0.250856, 0.291390},
    {155, 0.873741, 0.326906, 0.216886}, {172, 0.935747, 0.423831, 0.135440}, {188, 0.972590, 0.529798, 0.053324},
    {195, 0.981895, 0.579392, 0.026250}, {200, 0.985952, 0.615750, 0.025592}, {205, 0.987819, 0.652773, 0.045581},
    {214, 0.985566, 0.720782, 0.112229}, {224, 0.974638, 0.797692, 0.206332}, {233, 0.958720, 0.866624, 0.310820},
    {240, 0.947594, 0.917399, 0.410665}, {246, 0.949545, 0.955063, 0.507860}, {252, 0.971162, 0.985282, 0.602154},
    {255, 0.988362, 0.998364, 0.644924},
};
// coolwarm: 20 of matplotlib's 256 entries, as {entry, r, g, b} (entry i sits at i / 255).
const Knot kCoolwarm[] = {
    {0, 0.229806, 0.298718, 0.753683}, {18, 0.313946, 0.420052, 0.854993}, {34, 0.394042, 0.522413, 0.924916},
    {49, 0.473070, 0.611077, 0.970634}, {64, 0.554312, 0.690097, 0.995516}, {79, 0.635474, 0.756714, 0.998297},
    {94, 0.713852, 0.808857, 0.979386}, {109, 0.786721, 0.844807, 0.939810}, {125, 0.855378, 0.863778, 0.876587},
    {130, 0.875557, 0.860242, 0.851430}, {144, 0.925563, 0.825517, 0.771136}, {159, 0.958176, 0.771234, 0.680301},
    {174, 0.969522, 0.700833, 0.587508}, {189, 0.960490, 0.616276, 0.495467}, {204, 0.931831, 0.519086, 0.406480},
    {220, 0.880896, 0.402331, 0.317115}, {235, 0.815508, 0.277781, 0.240294}, {242, 0.779745, 0.210305, 0.207104},
    {247, 0.752704, 0.157576, 0.184258}, {255, 0.705673, 0.015556, 0.150233},
};

/// A 256-entry colour map's knots over [0, 1] with ParaView's default
/// opacity for volumes: a ramp from 0 at the low end to 1 at the high end.
template <size_t N>
std::vector<std::array<double, 5>> colourMap(const Knot (&k)[N]) {
  std::vector<std::array<double, 5>> p;
  for (const Knot& q : k) p.push_back({q.entry / 255.0, q.r, q.g, q.b, q.entry / 255.0});
  return p;
}

struct Preset {
  const char* name;
  bool hounsfield;  ///< values in HU (kept), else over [0, 1] (laid over the range)
  std::vector<std::array<double, 5>> points;
};

const std::vector<Preset>& presets() {
  static const std::vector<Preset> all{
      {"grey", false, {{0.0, 0, 0, 0, 0}, {1.0, 1, 1, 1, 0.5}}},
      {"fire", false, {{0.0, 0, 0, 0, 0}, {0.25, 0.6, 0.05, 0.0, 0.02}, {0.6, 1.0, 0.5, 0.0, 0.2}, {1.0, 1.0, 1.0, 0.8, 0.8}}},
      {"bone", false, {{0.0, 0, 0, 0, 0}, {0.3, 0.5, 0.3, 0.2, 0}, {0.45, 0.9, 0.8, 0.7, 0.3}, {1.0, 1.0, 1.0, 1.0, 0.9}}},
      {"demo", false,
       {{0.0, 0, 0, 0, 0},
        {0.18, 0.1, 0.2, 0.6, 0.0},
        {0.3, 0.2, 0.5, 1.0, 0.06},
        {0.5, 0.1, 0.9, 0.6, 0.1},
        {0.7, 1.0, 0.8, 0.2, 0.4},
        {1.0, 1.0, 0.3, 0.1, 0.9}}},
      // ParaView's "Grayscale" with its default volume opacity (0 to 1);
      // "grey" above is clvr's older, more transparent default.
      {"grayscale", false, {{0.0, 0, 0, 0, 0}, {1.0, 1, 1, 1, 1}}},
      {"viridis", false, colourMap(kViridis)},
      {"inferno", false, colourMap(kInferno)},
      {"cool-warm", false, colourMap(kCoolwarm)},
      // The radiologists' bone window (level 400, width 1800: -500..1300 HU):
      // soft tissue and fat transparent, bone from 150 HU up ivory to white.
      {"ct-bone", true,
       {{-500, 0, 0, 0, 0},
        {150, 0.55, 0.25, 0.15, 0},
        {300, 0.9, 0.82, 0.6, 0.35},
        {700, 1.0, 0.95, 0.85, 0.7},
        {1300, 1, 1, 1, 0.9}}},
      // The soft-tissue window (level 40, width 400: -160..240 HU): air
      // transparent, fat faint, muscle and organs red to skin, bone white.
      {"ct-soft-tissue", true,
       {{-160, 0, 0, 0, 0},
        {-100, 0.6, 0.3, 0.2, 0.02},
        {40, 0.85, 0.45, 0.35, 0.15},
        {150, 0.95, 0.75, 0.6, 0.3},
        {240, 1, 1, 1, 0.6}}},
  };
  return all;
}

}  // namespace

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Preset& p : presets()) n.push_back(p.name);
    return n;
  }();
  return names;
}

std::string presetNameList() {
  std::string s;
  for (const std::string& n : presetNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::optional<TransferFunction> presetTransferFunction(const std::string& name, double vlo, double vhi,
                                                       const TfWindow& window) {
  for (const Preset& p : presets()) {
    if (name != p.name) continue;
    TransferFunction tf;
    tf.points = p.points;
    if (p.hounsfield) return window ? rescaleTransferFunction(tf, (*window)[0], (*window)[1]) : tf;
    const double lo = window ? (*window)[0] : vlo, hi = window ? (*window)[1] : vhi;
    for (auto& q : tf.points) q[0] = lo + q[0] * (hi - lo);
    return tf;
  }
  return std::nullopt;
}

}  // namespace clvr
