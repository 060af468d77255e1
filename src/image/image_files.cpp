// The image module, loaded on first use, and the calls through it.
#include "image/image_files.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "image/image_module_abi.h"
#include "util/error.h"

namespace clvr {
namespace {

// PixelType mirrors clvr_pixel value for value: calls pass one as the other.
static_assert(int(PixelType::U8) == CLVR_PIXEL_U8 && int(PixelType::I16) == CLVR_PIXEL_I16 &&
              int(PixelType::Half) == CLVR_PIXEL_HALF && int(PixelType::F64) == CLVR_PIXEL_F64 &&
              int(PixelType::Other) == CLVR_PIXEL_OTHER);

/// An object in the binary that holds this code, for dladdr.
const char g_anchor = 0;

/// Where the module may be, in order: $CLVR_IMAGE_MODULE (a file: if set,
/// only there), else beside the binary holding this code (the CLI, libclvr.so or the Python
/// module: found by dladdr), in its clvr/ folder (libclvr.so's install
/// tree), in ../<libdir>/clvr (the CLI's), then the build tree and the
/// install prefix this clvr was configured for.
std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  // Set, it is the only place (a packager's layout, or a test's "none").
  if (const char* env = std::getenv("CLVR_IMAGE_MODULE"); env && *env) return {env};
  const std::string name = CLVR_IMAGE_MODULE_NAME;
  Dl_info info{};
  if (::dladdr(&g_anchor, &info) && info.dli_fname) {
    std::error_code ec;
    std::filesystem::path self = std::filesystem::canonical(info.dli_fname, ec);
    if (ec) self = info.dli_fname;
    const std::filesystem::path dir = self.parent_path();
    for (const std::filesystem::path& d : {dir, dir / "clvr", dir / ".." / CLVR_INSTALL_LIBDIR / "clvr"})
      paths.push_back((d / name).lexically_normal().string());
  }
  for (const char* fixed : {CLVR_IMAGE_MODULE_BUILD_PATH, CLVR_IMAGE_MODULE_INSTALL_PATH})
    if (std::find(paths.begin(), paths.end(), fixed) == paths.end()) paths.emplace_back(fixed);
  return paths;
}

const clvr_image_module* load() {
  std::string tried, reason = "not found";
  for (const std::string& path : candidates()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = ::dlerror();
      reason = e ? e : "dlopen failed";
      continue;
    }
    using Entry = const clvr_image_module* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "clvr_image_module_v1"));
    const clvr_image_module* m = entry ? entry() : nullptr;
    if (m && m->abi == CLVR_IMAGE_MODULE_ABI) return m;  // kept loaded for the process's life
    reason = fmt(path, " is another clvr's image module");
    ::dlclose(handle);
  }
  if (reason == "not found") reason = fmt("not in ", tried);
  throw std::runtime_error(fmt("cannot load clvr's image module ", CLVR_IMAGE_MODULE_NAME, " (", reason,
                               "): reinstall clvr, or set CLVR_IMAGE_MODULE to its path"));
}

const clvr_image_module& module() {
  static const clvr_image_module* m = load();  // once per process, thread-safe
  return *m;
}

std::string text(const char* buf) { return buf[0] ? std::string(buf) : std::string("unknown error"); }

}  // namespace

int pixelBytes(PixelType type) {
  switch (type) {
    case PixelType::U8:
    case PixelType::I8: return 1;
    case PixelType::U16:
    case PixelType::I16:
    case PixelType::Half: return 2;
    case PixelType::U32:
    case PixelType::I32:
    case PixelType::F32: return 4;
    case PixelType::F64: return 8;
    case PixelType::Other: return 0;
  }
  return 0;
}

std::string writeImageFile(const std::string& path, int width, int height, int channels, PixelType type,
                           const void* pixels, int pages, int jpeg_quality) {
  char err[512] = {};
  if (module().write(path.c_str(), width, height, channels, int(type), pages, pixels, jpeg_quality, err,
                     sizeof err))
    return {};
  return text(err);
}

std::unique_ptr<ImageFile> ImageFile::open(const std::string& path, std::string& error) {
  char err[512] = {};
  void* handle = module().open(path.c_str(), err, sizeof err);
  if (!handle) {
    error = text(err);
    return nullptr;
  }
  return std::unique_ptr<ImageFile>(new ImageFile(handle));
}

ImageFile::~ImageFile() { module().close(handle_); }

bool ImageFile::seek(int subimage, ImageFileSpec& spec) {
  clvr_image_spec s{};
  if (!module().seek(handle_, subimage, &s)) return false;
  spec.width = s.width, spec.height = s.height, spec.depth = s.depth, spec.channels = s.channels;
  spec.type = s.pixel >= 0 && s.pixel <= CLVR_PIXEL_OTHER ? PixelType(s.pixel) : PixelType::Other;
  spec.type_name = s.pixel_name;
  return true;
}

bool ImageFile::readRows(int subimage, int y0, int y1, int c0, int c1, PixelType type, void* out,
                         std::string& error) {
  char err[512] = {};
  if (module().read(handle_, subimage, y0, y1, c0, c1, int(type), out, err, sizeof err)) return true;
  error = text(err);
  return false;
}

bool ImageFile::readAll(PixelType type, std::vector<std::byte>& out, ImageFileSpec& spec, std::string& error) {
  if (!seek(0, spec)) {
    error = "no image in the file";
    return false;
  }
  out.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.channels) * size_t(pixelBytes(type)));
  return readRows(0, 0, spec.height, 0, spec.channels, type, out.data(), error);
}

bool imageFormatAvailable(const std::string& name) {
  const std::string list = module().input_formats();
  for (size_t p = 0; p <= list.size();) {
    const size_t q = std::min(list.find(',', p), list.size());
    if (list.compare(p, q - p, name) == 0) return true;
    p = q + 1;
  }
  return false;
}

void loadImageModule() { (void)module(); }

}  // namespace clvr
