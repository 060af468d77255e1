// Image slices through OpenImageIO as a volume.
#include "io/image_stack_reader.h"

#include <glob.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "io/converting_reader.h"
#include "io/header_text.h"
#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

namespace {

// OIIO's error text for a failed open, on one line.
std::string oiioError() {
  std::string e = OIIO::geterror();
  for (char& c : e)
    if (c == '\n' || c == '\r') c = ' ';
  return trimmed(e).empty() ? "unreadable image" : trimmed(e);
}

bool fileTypeFromOiio(const OIIO::TypeDesc& t, FileType& out) {
  switch (t.basetype) {
    case OIIO::TypeDesc::UINT8: out = FileType::U8; return true;
    case OIIO::TypeDesc::INT8: out = FileType::I8; return true;
    case OIIO::TypeDesc::UINT16: out = FileType::U16; return true;
    case OIIO::TypeDesc::INT16: out = FileType::I16; return true;
    case OIIO::TypeDesc::UINT32: out = FileType::U32; return true;
    case OIIO::TypeDesc::INT32: out = FileType::I32; return true;
    case OIIO::TypeDesc::HALF:  // read as float: exact
    case OIIO::TypeDesc::FLOAT: out = FileType::F32; return true;
    case OIIO::TypeDesc::DOUBLE: out = FileType::F64; return true;
    default: return false;
  }
}

OIIO::TypeDesc oiioType(FileType t) {
  switch (t) {
    case FileType::U8: return OIIO::TypeDesc::UINT8;
    case FileType::I8: return OIIO::TypeDesc::INT8;
    case FileType::U16: return OIIO::TypeDesc::UINT16;
    case FileType::I16: return OIIO::TypeDesc::INT16;
    case FileType::U32: return OIIO::TypeDesc::UINT32;
    case FileType::I32: return OIIO::TypeDesc::INT32;
    case FileType::F32: return OIIO::TypeDesc::FLOAT;
    case FileType::F64: return OIIO::TypeDesc::DOUBLE;
  }
  return OIIO::TypeDesc::UINT8;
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

bool imageFormatAvailable(const std::string& name) {
  const std::string list = OIIO::get_string_attribute("input_format_list");
  for (size_t p = 0; p <= list.size();) {
    const size_t q = std::min(list.find(',', p), list.size());
    if (list.compare(p, q - p, name) == 0) return true;
    p = q + 1;
  }
  return false;
}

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
  OIIO::TypeDesc type0;
  const auto check = [&](const std::string& file, int subimage, const OIIO::ImageSpec& spec) {
    const std::string slice = multipage_ ? fmt(file, ": page ", subimage) : file;
    if (spec.depth > 1)
      throw InputError(fmt(slice, ": is a volume image of depth ", spec.depth, " (expected 2D slices)"));
    if (subimage == 0 && file == files_[0]) {
      dims_[0] = spec.width, dims_[1] = spec.height;
      channels_ = spec.nchannels;
      type0 = spec.format;
      if (!fileTypeFromOiio(spec.format, type_))
        throw InputError(fmt(slice, ": pixel type ", spec.format.c_str(),
                             " is not supported (expected 8-, 16- or 32-bit integers or floats)"));
      return;
    }
    if (spec.width != dims_[0] || spec.height != dims_[1])
      throw InputError(fmt(slice, ": slice is ", spec.width, "x", spec.height, " but slice 0 is ", dims_[0], "x",
                           dims_[1], " (expected every slice the same size)"));
    if (spec.nchannels != channels_ || spec.format != type0)
      throw InputError(fmt(slice, ": slice has ", spec.nchannels, " channels of ", spec.format.c_str(),
                           " but slice 0 has ", channels_, " of ", type0.c_str(),
                           " (expected every slice the same type)"));
  };
  if (files_.size() == 1) {
    auto in = OIIO::ImageInput::open(files_[0]);
    if (!in) throw InputError(fmt(files_[0], ": cannot read the image: ", oiioError()));
    int pages = 0;
    multipage_ = true;
    while (in->seek_subimage(pages, 0)) check(files_[0], pages, in->spec()), ++pages;
    dims_[2] = pages;
  } else {
    for (const auto& f : files_) {
      auto in = OIIO::ImageInput::open(f);
      if (!in) throw InputError(fmt(f, ": cannot read the slice: ", oiioError()));
      check(f, 0, in->spec());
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
  std::unique_ptr<OIIO::ImageInput> in;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z) {
    const std::string& file = multipage_ ? files_[0] : files_[size_t(z)];
    if (!in || !multipage_) {
      in = OIIO::ImageInput::open(file);
      if (!in) throw InputError(fmt(file, ": cannot read the slice: ", oiioError()));
    }
    const int sub = multipage_ ? int(z) : 0;
    // Channel 0 only, converted by OIIO to the slice's own type (no change).
    if (!in->read_scanlines(sub, 0, int(box.lo[1]), int(box.hi[1]), 0, 0, 1, oiioType(type_), rows.data()))
      throw InputError(fmt(file, ": reading slice ", z, " failed: ", trimmed(in->geterror())));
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
