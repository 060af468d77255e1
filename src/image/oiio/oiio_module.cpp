// The image module (image_module_abi.h) over OpenImageIO: compiled into
// libclvr_image.so, the one part of clvr that links OpenImageIO, and loaded
// by the core only when an image is read or written.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "image/image_module_abi.h"

namespace {

/// `text` on one line, into `err` (never more than err_size bytes).
void setError(char* err, size_t err_size, std::string text) {
  if (!err || err_size == 0) return;
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.empty()) text = "unreadable image";
  const size_t n = std::min(text.size(), err_size - 1);
  std::memcpy(err, text.data(), n);
  err[n] = '\0';
}

OIIO::TypeDesc typeOf(int pixel) {
  switch (pixel) {
    case CLVR_PIXEL_U8: return OIIO::TypeDesc::UINT8;
    case CLVR_PIXEL_I8: return OIIO::TypeDesc::INT8;
    case CLVR_PIXEL_U16: return OIIO::TypeDesc::UINT16;
    case CLVR_PIXEL_I16: return OIIO::TypeDesc::INT16;
    case CLVR_PIXEL_U32: return OIIO::TypeDesc::UINT32;
    case CLVR_PIXEL_I32: return OIIO::TypeDesc::INT32;
    case CLVR_PIXEL_HALF: return OIIO::TypeDesc::HALF;
    case CLVR_PIXEL_F32: return OIIO::TypeDesc::FLOAT;
    case CLVR_PIXEL_F64: return OIIO::TypeDesc::DOUBLE;
    default: return OIIO::TypeDesc::UNKNOWN;
  }
}

int pixelOf(const OIIO::TypeDesc& t) {
  switch (t.basetype) {
    case OIIO::TypeDesc::UINT8: return CLVR_PIXEL_U8;
    case OIIO::TypeDesc::INT8: return CLVR_PIXEL_I8;
    case OIIO::TypeDesc::UINT16: return CLVR_PIXEL_U16;
    case OIIO::TypeDesc::INT16: return CLVR_PIXEL_I16;
    case OIIO::TypeDesc::UINT32: return CLVR_PIXEL_U32;
    case OIIO::TypeDesc::INT32: return CLVR_PIXEL_I32;
    case OIIO::TypeDesc::HALF: return CLVR_PIXEL_HALF;
    case OIIO::TypeDesc::FLOAT: return CLVR_PIXEL_F32;
    case OIIO::TypeDesc::DOUBLE: return CLVR_PIXEL_F64;
    default: return CLVR_PIXEL_OTHER;
  }
}

const char* inputFormats() {
  static const std::string list = OIIO::get_string_attribute("input_format_list");
  return list.c_str();
}

int writeImage(const char* path, int width, int height, int channels, int pixel, int pages, const void* pixels,
               int quality, char* err, size_t err_size) {
  const OIIO::TypeDesc type = typeOf(pixel);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return setError(err, err_size, "OpenImageIO cannot write this format: " + OIIO::geterror()), 0;
  OIIO::ImageSpec spec(width, height, channels, type);
  if (quality > 0) spec.attribute("Compression", "jpeg:" + std::to_string(quality));
  const size_t page_bytes = size_t(width) * size_t(height) * size_t(channels) * type.size();
  bool ok = true;
  if (pages > 1) {
    if (!out->supports("multiimage")) return setError(err, err_size, "this format holds one image per file"), 0;
    std::vector<OIIO::ImageSpec> specs(size_t(pages), spec);
    ok = out->open(path, pages, specs.data());
  } else {
    ok = out->open(path, spec);
  }
  for (int p = 0; ok && p < pages; ++p) {
    if (p > 0) ok = out->open(path, spec, OIIO::ImageOutput::AppendSubimage);
    ok = ok && out->write_image(type, static_cast<const char*>(pixels) + size_t(p) * page_bytes);
  }
  ok = out->close() && ok;
  if (!ok) setError(err, err_size, out->geterror());
  return ok ? 1 : 0;
}

void* openImage(const char* path, char* err, size_t err_size) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return setError(err, err_size, OIIO::geterror()), nullptr;
  return in.release();
}

int seekImage(void* file, int subimage, clvr_image_spec* spec) {
  auto* in = static_cast<OIIO::ImageInput*>(file);
  if (!in->seek_subimage(subimage, 0)) return 0;
  const OIIO::ImageSpec& s = in->spec();
  spec->width = s.width, spec->height = s.height, spec->depth = s.depth, spec->channels = s.nchannels;
  spec->pixel = pixelOf(s.format);
  std::snprintf(spec->pixel_name, sizeof spec->pixel_name, "%s", s.format.c_str());
  return 1;
}

int readImage(void* file, int subimage, int y0, int y1, int c0, int c1, int pixel, void* out, char* err,
              size_t err_size) {
  auto* in = static_cast<OIIO::ImageInput*>(file);
  if (in->read_scanlines(subimage, 0, y0, y1, 0, c0, c1, typeOf(pixel), out)) return 1;
  setError(err, err_size, in->geterror());
  return 0;
}

void closeImage(void* file) { delete static_cast<OIIO::ImageInput*>(file); }

}  // namespace

extern "C" __attribute__((visibility("default"))) const clvr_image_module* clvr_image_module_v1(void) {
  static const clvr_image_module table = {CLVR_IMAGE_MODULE_ABI, inputFormats, writeImage, openImage,
                                          seekImage,             readImage,    closeImage};
  return &table;
}
