/* Composites one block image under the frame (front to back: the frame holds
 * everything in front of the block, CONVENTIONS.md "Compositing").
 * Launch: 2D over the block's footprint (footprint.zw), one work-item per pixel.
 * Inputs: block_image, premultiplied RGBA with row pitch width.
 * Output: frame, updated in place over the footprint. */
__kernel void composite_under(const int4 footprint, const int width, __global const float4* block_image,
                              __global float4* frame) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= footprint.z || gy >= footprint.w) return;
  const size_t i = (size_t)(footprint.y + gy) * (size_t)width + (size_t)(footprint.x + gx);
  const float4 front = frame[i];
  frame[i] = front + (1.0f - front.w) * block_image[i];
}

/* Fills a window of the frame with `value` (the empty pixel: 0, or a
 * projection's empty accumulator): a frame of which only that window is
 * read back (an MPI rank's footprint) need not be cleared elsewhere.
 * Launch: 2D over window.zw. */
__kernel void fill_window(const int4 window, const int width, const float4 value, __global float4* frame) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= window.z || gy >= window.w) return;
  frame[(size_t)(window.y + gy) * (size_t)width + (size_t)(window.x + gx)] = value;
}
