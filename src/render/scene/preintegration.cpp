// Pre-integrated transfer-function tables, integrated segment by segment.
#include "render/scene/preintegration.h"

#include <cmath>
#include <mutex>

#include "render/scene/projection.h"
#include "util/error.h"

namespace clvr {

TfTable buildPreintTable(const TransferFunction& tf, double step, int size) {
  CLVR_CHECK(size >= 2 && !tf.points.empty() && step > 0.0);
  const double lo = tf.lo(), hi = tf.hi();
  const int fine = (size - 1) * kPreintSub;  // midpoints between table values
  const auto value = [&](double u) { return hi > lo ? lo + (hi - lo) * u / double(size - 1) : lo; };
  const auto extinction = [&](const std::array<double, 4>& c) {
    return -std::log1p(-std::min(c[3], 1.0 - 1e-15)) / tf.unit_distance;
  };
  // Extinction and colour at the table values and at the midpoints.
  std::vector<double> tau_at(static_cast<size_t>(size)), tau_mid(static_cast<size_t>(fine));
  std::vector<std::array<double, 3>> rgb_at(static_cast<size_t>(size)), rgb_mid(static_cast<size_t>(fine));
  for (int i = 0; i < size; ++i) {
    const auto c = tf.evaluate(value(i));
    tau_at[size_t(i)] = extinction(c);
    rgb_at[size_t(i)] = {c[0], c[1], c[2]};
  }
  for (int q = 0; q < fine; ++q) {
    const auto c = tf.evaluate(value((q + 0.5) / kPreintSub));
    tau_mid[size_t(q)] = extinction(c);
    rgb_mid[size_t(q)] = {c[0], c[1], c[2]};
  }

  TfTable t;
  t.size = size;
  t.preintegrated = true;
  t.lo = float(lo);
  t.scale = hi > lo ? float(double(size - 1) / (hi - lo)) : 0.0f;
  t.entries.resize(size_t(size) * size_t(size));
  t.opaque_at.resize(size_t(size));
  t.opaque_between.resize(size_t(fine));
  for (int i = 0; i < size; ++i) {
    // A constant segment: the closed form.
    const double a = -std::expm1(-tau_at[size_t(i)] * step);
    const auto& c = rgb_at[size_t(i)];
    t.entries[size_t(i) * size_t(size) + size_t(i)] = {float(c[0] * a), float(c[1] * a), float(c[2] * a), float(a)};
    t.opaque_at[size_t(i)] = tau_at[size_t(i)] > 0.0;
  }
  for (int q = 0; q < fine; ++q) t.opaque_between[size_t(q)] = tau_mid[size_t(q)] > 0.0;

  // Segments |j - i| intervals long take kPreintSub*|j - i| substeps of equal
  // length, one per midpoint crossed, composited front to back.
  std::vector<double> alpha_mid(static_cast<size_t>(fine));
  for (int span = 1; span < size; ++span) {
    const double h = step / double(span * kPreintSub);
    for (int q = 0; q < fine; ++q) alpha_mid[size_t(q)] = -std::expm1(-tau_mid[size_t(q)] * h);
    for (int i = 0; i + span < size; ++i) {
      const int j = i + span;
      const int q0 = i * kPreintSub, q1 = j * kPreintSub;
      double up[4] = {0, 0, 0, 0}, down[4] = {0, 0, 0, 0};  // front i -> back j, and j -> i
      for (int q = q0; q < q1; ++q) {
        const double a = alpha_mid[size_t(q)], k = (1.0 - up[3]) * a;
        const auto& c = rgb_mid[size_t(q)];
        up[0] += k * c[0], up[1] += k * c[1], up[2] += k * c[2], up[3] += k;
      }
      for (int q = q1 - 1; q >= q0; --q) {
        const double a = alpha_mid[size_t(q)], k = (1.0 - down[3]) * a;
        const auto& c = rgb_mid[size_t(q)];
        down[0] += k * c[0], down[1] += k * c[1], down[2] += k * c[2], down[3] += k;
      }
      t.entries[size_t(j) * size_t(size) + size_t(i)] = {float(up[0]), float(up[1]), float(up[2]), float(up[3])};
      t.entries[size_t(i) * size_t(size) + size_t(j)] = {float(down[0]), float(down[1]), float(down[2]),
                                                         float(down[3])};
    }
  }
  t.indexOpacity();
  return t;
}

TfTable classificationTable(const RenderSettings& s, double step) {
  if (isProjection(s.mode)) return buildUncorrectedTfTable(s.tf, s.tf_table_size);
  if (s.classify != Classify::Preintegrated) return buildTfTable(s.tf, step, s.tf_table_size);
  // Frames that keep the transfer function and the step (an orbit, a
  // benchmark's repeats) reuse the last pre-integrated table (~50 ms to build).
  static std::mutex mutex;
  static TransferFunction last_tf;
  static double last_step = 0.0;
  static TfTable last;
  std::lock_guard<std::mutex> lock(mutex);
  if (last.size != s.preint_table_size || last_step != step || last_tf.points != s.tf.points ||
      last_tf.unit_distance != s.tf.unit_distance) {
    last = buildPreintTable(s.tf, step, s.preint_table_size);
    last_tf = s.tf;
    last_step = step;
  }
  return last;
}

}  // namespace clvr
