// Pre-integrated classification (Engel, Kraus and Ertl 2001): the 2D table
// over (front value, back value) of a ray segment one step long along which
// the data varies linearly, and the choice of table a render classifies
// through.
#pragma once

#include "render/scene/render_settings.h"
#include "render/scene/transfer_function.h"

namespace clvr {

/// The pre-integrated table of `tf` for segments `step` world units long:
/// entry (i, j) = entries[j*size + i] holds the premultiplied RGB and opacity
/// of a segment whose value runs linearly from value i to value j (values
/// evenly spaced from tf.lo() to tf.hi()). Emission and absorption are
/// integrated with self-attenuation (no Engel approximation): the extinction
/// of the exact piecewise-linear transfer function is -ln(1 - a) /
/// unit_distance (a capped below 1 by 1e-15), sampled at kPreintSub
/// midpoints per table interval. Values outside the table clamp to its ends.
TfTable buildPreintTable(const TransferFunction& tf, double step, int size = 256);

/// Midpoints per table interval of the integration in buildPreintTable.
constexpr int kPreintSub = 2;

/// The table a render classifies through: buildTfTable for Classify::Post,
/// buildPreintTable for Classify::Preintegrated, for step `step`; in the
/// projection modes buildUncorrectedTfTable (no step). The last
/// pre-integrated table is kept and returned again while the transfer
/// function, step and size stay the same.
TfTable classificationTable(const RenderSettings& s, double step);

}  // namespace clvr
