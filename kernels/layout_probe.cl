/* Reports the device's size of each shared struct and the offsets of the
 * members after padding, so a test can compare them with the host's layout.
 * Launch: one work-item. Output: out[0..] = sizes and offsets, in the order
 * listed below. */
#include "shared/types.h"
#include "shared/shading.h"

#define OFFSET(T, m) ((uint)((size_t) & (((T*)0)->m)))

__kernel void layout_probe(__global uint* out) {
  out[0] = sizeof(ClvrCamera);
  out[1] = OFFSET(ClvrCamera, inv_spacing);
  out[2] = OFFSET(ClvrCamera, width);
  out[3] = OFFSET(ClvrCamera, ortho);
  out[4] = sizeof(ClvrBlock);
  out[5] = OFFSET(ClvrBlock, footprint);
  out[6] = OFFSET(ClvrBlock, step);
  out[7] = OFFSET(ClvrBlock, tf_size);
  out[8] = OFFSET(ClvrBlock, ert);
  out[9] = OFFSET(ClvrBlock, macro_dims);
  out[10] = OFFSET(ClvrBlock, leaf);
  out[11] = sizeof(ClvrShade);
  out[12] = OFFSET(ClvrShade, iso_rgb);
  out[13] = OFFSET(ClvrShade, iso);
}
