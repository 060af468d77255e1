// The transfer function of CONVENTIONS.md: piecewise-linear RGBA control
// points in data units, read from JSON or named presets, and the table the
// kernels and the reference both classify through.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/volume_info.h"
#include "shared/types.h"

namespace clvr {

/// Control points [value, r, g, b, a], sorted by value; `a` is the opacity of
/// a slab `unit_distance` world units thick.
struct TransferFunction {
  std::vector<std::array<double, 5>> points;
  double unit_distance = 1.0;

  /// RGBA at `value`, piecewise linear, clamped outside the points.
  std::array<double, 4> evaluate(double value) const;
  double lo() const { return points.front()[0]; }
  double hi() const { return points.back()[0]; }
};

/// Parses a JSON transfer function; throws InputError naming the file.
TransferFunction parseTransferFunction(const std::string& json_text, const std::string& what);

/// --window: the value range [lo, hi] (lo < hi) a transfer function is laid over.
using TfWindow = std::optional<std::array<double, 2>>;

/// `tf` with its control points' values mapped linearly from their span
/// [lo(), hi()] onto [lo, hi] (a single point moves to lo); colours and
/// opacities unchanged.
TransferFunction rescaleTransferFunction(const TransferFunction& tf, double lo, double hi);

/// `arg` is a preset name (render/tf_presets.h: colour maps laid over the
/// window, else over the value range [vlo, vhi]; CT presets in Hounsfield
/// units), a file path (clvr's {"points": ...} or a ParaView colour-map
/// array, whose entry `name` is taken: render/paraview_colormap.h), or
/// inline JSON: an object as in a file, or its list of points
/// "[[v, r, g, b, a], ...]". A file's or inline function's values are data
/// units; with a window their span is rescaled onto it. `name` is for
/// ParaView files only. Throws InputError with one line naming the flag.
TransferFunction loadTransferFunction(const std::string& arg, const std::string& name, const TfWindow& window,
                                      double vlo, double vhi);
/// loadTransferFunction without an entry name or window.
TransferFunction loadTransferFunction(const std::string& arg, double vlo, double vhi);

/// The sampled table: premultiplied colour and opacity corrected for `step`
/// (alpha = 1 - (1 - a)^(step / unit_distance)) at `size` evenly spaced values
/// from lo() to hi(). Linear interpolation between entries is the classifier.
/// A pre-integrated table (src/render/preintegration.h) uses the same struct
/// with size x size entries over (front, back) value pairs.
struct TfTable {
  std::vector<clvr_float4> entries;
  float lo = 0.0f;     ///< value of entry 0
  float scale = 0.0f;  ///< entries per data unit: (size - 1) / (hi - lo), 0 for a single point
  int size = 0;        ///< entries per axis
  bool preintegrated = false;
  /// Pre-integrated only: whether the extinction is non-zero at each table
  /// value (size flags) and at each midpoint the integration uses between
  /// them (kSub per interval).
  std::vector<uint8_t> opaque_at, opaque_between;
  /// Prefix counts of the non-zero opacities (entries' w, or opaque_at when
  /// pre-integrated; between: opaque_between), one longer than what they
  /// count, so transparentOver is two subtractions per call. Built by
  /// indexOpacity, which every table builder calls last.
  std::vector<uint32_t> opaque_prefix, between_prefix;

  /// Whether every value in [vlo, vhi] classifies to zero opacity through this
  /// table (what empty-space culling asks). O(1): culling asks it once per
  /// macro-cell per frame.
  bool transparentOver(double vlo, double vhi) const;
  /// (Re)builds the prefix counts from entries / opaque_at / opaque_between.
  void indexOpacity();
};
TfTable buildTfTable(const TransferFunction& tf, double step, int size = 4096);
/// The table of the projection modes (render/scene/projection.h): the same
/// entries without opacity correction, premultiplied (a*r, a*g, a*b, a): a
/// projected value is no slab of any thickness.
TfTable buildUncorrectedTfTable(const TransferFunction& tf, int size = 4096);

/// transparentOver by scanning every entry the interval touches, O(size):
/// the reference the prefix counts are tested and benchmarked against.
bool transparentOverByScan(const TfTable& t, double vlo, double vhi);

}  // namespace clvr
