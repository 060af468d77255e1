/* The image module's C interface: what clvr asks of OpenImageIO, behind one
 * function table that the core loads with dlopen on first use
 * (image_files.h). OpenImageIO and the 260 libraries it brings in
 * (FFmpeg, OpenCV, GStreamer, DCMTK, OpenVDB, ...) took ~0.3 s of every clvr
 * process's start-up, in `clvr info`, `import clvr` and each test, most of
 * which never read or write an image. Plain C types only: the module is
 * self-contained (no clvr code, no exceptions across the boundary), so it
 * loads the same way into the CLI, libclvr.so and the Python module. */
#pragma once

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped when the table changes: a module of another version is refused. */
#define CLVR_IMAGE_MODULE_ABI 1

/* Pixel types, as OpenImageIO's TypeDesc base types. */
enum clvr_pixel {
  CLVR_PIXEL_U8,
  CLVR_PIXEL_I8,
  CLVR_PIXEL_U16,
  CLVR_PIXEL_I16,
  CLVR_PIXEL_U32,
  CLVR_PIXEL_I32,
  CLVR_PIXEL_HALF,
  CLVR_PIXEL_F32,
  CLVR_PIXEL_F64,
  CLVR_PIXEL_OTHER
};

typedef struct clvr_image_spec {
  int width, height, depth, channels;
  int pixel;              /* enum clvr_pixel */
  char pixel_name[32];    /* OpenImageIO's name of the type ("uint16"), for messages */
} clvr_image_spec;

typedef struct clvr_image_module {
  int abi; /* CLVR_IMAGE_MODULE_ABI */
  /* Comma-separated names of the formats OpenImageIO reads ("tiff,png,dicom,..."). */
  const char* (*input_formats)(void);
  /* Writes `pages` images of width x height x channels values of `pixel`,
   * stored one after another in `pixels`, to `path`; its extension picks the
   * format, and pages > 1 makes one multi-page file. quality > 0: JPEG
   * quality. Returns 1, or 0 with a one-line error in err. */
  int (*write)(const char* path, int width, int height, int channels, int pixel, int pages, const void* pixels,
               int quality, char* err, size_t err_size);
  /* An open image file, or NULL with a one-line error in err. */
  void* (*open)(const char* path, char* err, size_t err_size);
  /* Fills `spec` for subimage (page) `subimage`; 0 when there is none. */
  int (*seek)(void* file, int subimage, clvr_image_spec* spec);
  /* Rows [y0, y1) of channels [c0, c1) of `subimage`, converted to `pixel`,
   * into `out` (x fastest, then channel-interleaved). 1, or 0 with err. */
  int (*read)(void* file, int subimage, int y0, int y1, int c0, int c1, int pixel, void* out, char* err,
              size_t err_size);
  void (*close)(void* file);
} clvr_image_module;

/* The module's one exported symbol. */
const clvr_image_module* clvr_image_module_v1(void);

#ifdef __cplusplus
}
#endif
