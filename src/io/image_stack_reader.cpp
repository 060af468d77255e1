// Image slices through OpenImageIO (the image module, image/image_files.h) as a volume.
#include "io/image_stack_reader.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "image/image_files.h"
#include "io/converting_reader.h"
#include "io/header_text.h"
#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

namespace {

bool fileTypeOf(PixelType t, FileType& out) {
  switch (t) {
    case PixelType::U8: out = FileType::U8; return true;
    case PixelType::I8: out = FileType::I8; return true;
    case PixelType::U16: out = FileType::U16; return true;
    case PixelType::I16: out = FileType::I16; return true;
    case PixelType::U32: out = FileType::U32; return true;
    case PixelType::I32: out = FileType::I32; return true;
    case PixelType::Half:  // read as float: exact
    case PixelType::F32: out = FileType::F32; return true;
    case PixelType::F64: out = FileType::F64; return true;
    case PixelType::Other: return false;
  }
  return false;
}

PixelType pixelTypeOf(FileType t) {
  switch (t) {
    case FileType::U8: return PixelType::U8;
    case FileType::I8: return PixelType::I8;
    case FileType::U16: return PixelType::U16;
    case FileType::I16: return PixelType::I16;
    case FileType::U32: return PixelType::U32;
    case FileType::I32: return PixelType::I32;
    case FileType::F32: return PixelType::F32;
    case FileType::F64: return PixelType::F64;
  }
  return PixelType::U8;
}

// Natural order: runs of digits compare by value, so slice2 < slice10.
bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace

std::vector<std::string> listSliceFiles(const std::string& spec) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    for (const auto& e : fs::directory_iterator(spec, ec)) {
      const std::string ext = lowered(e.path().extension().string());
      if (e.is_regular_file(ec) && (ext == ".tif" || ext == ".tiff" || ext == ".png" || ext == ".dcm"))
        files.push_back(e.path().string());
    }
    if (files.empty())
      throw InputError(fmt(spec, ": folder holds no .tif, .tiff, .png or .dcm slices (expected one image per slice)"));
  } else {
    glob_t g{};
    const int rc = ::glob(spec.c_str(), 0, nullptr, &g);
    for (size_t i = 0; rc == 0 && i < g.gl_pathc; ++i) files.push_back(g.gl_pathv[i]);
    globfree(&g);
    if (files.empty()) throw InputError(fmt("'", spec, "': no file matches the pattern (expected image slices)"));
  }
  std::sort(files.begin(), files.end(), naturalLess);
  return files;
}

ImageStackReader::ImageStackReader(std::vector<std::string> files, std::string what)
    : files_(std::move(files)), what_(std::move(what)) {
  CLVR_CHECK(!files_.empty());
  ImageFileSpec spec0;
  const auto check = [&](const std::string& file, int subimage, const ImageFileSpec& spec) {
    const std::string slice = multipage_ ? fmt(file, ": page ", subimage) : file;
    if (spec.depth > 1)
      throw InputError(fmt(slice, ": is a volume image of depth ", spec.depth, " (expected 2D slices)"));
    if (subimage == 0 && file == files_[0]) {
      dims_[0] = spec.width, dims_[1] = spec.height;
      channels_ = spec.channels;
      spec0 = spec;
      if (!fileTypeOf(spec.type, type_))
        throw InputError(fmt(slice, ": pixel type ", spec.type_name,
                             " is not supported (expected 8-, 16- or 32-bit integers or floats)"));
      return;
    }
    if (spec.width != dims_[0] || spec.height != dims_[1])
      throw InputError(fmt(slice, ": slice is ", spec.width, "x", spec.height, " but slice 0 is ", dims_[0], "x",
                           dims_[1], " (expected every slice the same size)"));
    if (spec.channels != channels_ || spec.type != spec0.type || spec.type_name != spec0.type_name)
      throw InputError(fmt(slice, ": slice has ", spec.channels, " channels of ", spec.type_name,
                           " but slice 0 has ", channels_, " of ", spec0.type_name,
                           " (expected every slice the same type)"));
  };
  std::string error;
  if (files_.size() == 1) {
    auto in = ImageFile::open(files_[0], error);
    if (!in) throw InputError(fmt(files_[0], ": cannot read the image: ", error));
    int pages = 0;
    multipage_ = true;
    for (ImageFileSpec spec; in->seek(pages, spec); ++pages) check(files_[0], pages, spec);
    dims_[2] = pages;
  } else {
    for (const auto& f : files_) {
      auto in = ImageFile::open(f, error);
      ImageFileSpec spec;
      if (!in) throw InputError(fmt(f, ": cannot read the slice: ", error));
      if (!in->seek(0, spec)) throw InputError(fmt(f, ": cannot read the slice: no image in the file"));
      check(f, 0, spec);
    }
    dims_[2] = int64_t(files_.size());
  }
}

ImageStackReader::~ImageStackReader() = default;

void ImageStackReader::readBox(const Box3& box, std::byte* out) const {
  VolumeInfo v;
  v.dims = dims_;
  checkBoxInVolume(box, v);
  std::lock_guard<std::mutex> lock(mu_);
  const size_t s = size_t(fileTypeBytes(type_));
  const int64_t ex = box.extent(0), ey = box.extent(1);
  const uint64_t row_bytes = uint64_t(dims_[0]) * uint64_t(ey) * s;
  std::vector<std::byte> rows(row_bytes);
  std::unique_ptr<ImageFile> in;
  std::string error;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z) {
    const std::string& file = multipage_ ? files_[0] : files_[size_t(z)];
    if (!in || !multipage_) {
      in = ImageFile::open(file, error);
      if (!in) throw InputError(fmt(file, ": cannot read the slice: ", error));
    }
    const int sub = multipage_ ? int(z) : 0;
    // Channel 0 only, converted to the slice's own type (no change).
    if (!in->readRows(sub, int(box.lo[1]), int(box.hi[1]), 0, 1, pixelTypeOf(type_), rows.data(), error))
      throw InputError(fmt(file, ": reading slice ", z, " failed: ", error));
    decoded_ += row_bytes;
    for (int64_t y = 0; y < ey; ++y)
      std::copy_n(rows.data() + (size_t(y) * size_t(dims_[0]) + size_t(box.lo[0])) * s, size_t(ex) * s,
                  out + ((size_t(z - box.lo[2]) * size_t(ey) + size_t(y)) * size_t(ex)) * s);
  }
}

uint64_t ImageStackReader::bytesDecoded() const {
  std::lock_guard<std::mutex> lock(mu_);
  return decoded_;
}

std::unique_ptr<RegionReader> openImageStack(const std::string& spec) {
  std::error_code ec;
  const bool single = fs::is_regular_file(spec, ec);
  std::vector<std::string> files = single ? std::vector<std::string>{spec} : listSliceFiles(spec);
  auto reader = std::make_unique<ImageStackReader>(files, single ? fmt("image '", spec, "'")
                                                                 : fmt("image slices '", spec, "'"));
  VolumeInfo v;
  v.dims = reader->dims();
  v.dtype = deviceTypeFor(reader->type(), false);
  validateVolumeInfo(v, spec);
  return std::make_unique<ConvertingReader>(std::move(reader), v, 1.0, 0.0, spec);
}

}  // namespace clvr
