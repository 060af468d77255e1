// Format detection and the reader factory.
#include "io/open_volume.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include "io/converting_reader.h"
#include "io/header_text.h"
#include "io/image_stack_reader.h"
#include "io/metaimage_reader.h"
#include "io/nifti_reader.h"
#include "io/nrrd_reader.h"
#include "io/raw_volume.h"
#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

static bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

static bool isGlob(const std::string& p) { return p.find_first_of("*?[") != std::string::npos; }

VolumeFormat detectFormat(const std::string& path) {
  const std::string l = lowered(path);
  if (endsWith(l, ".json")) return VolumeFormat::Sidecar;
  if (endsWith(l, ".nrrd") || endsWith(l, ".nhdr")) return VolumeFormat::Nrrd;
  if (endsWith(l, ".nii") || endsWith(l, ".nii.gz")) return VolumeFormat::Nifti;
  if (endsWith(l, ".mha") || endsWith(l, ".mhd")) return VolumeFormat::MetaImage;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return VolumeFormat::ImageStack;
  if (!fs::exists(path, ec) && isGlob(path)) return VolumeFormat::ImageStack;
  if (endsWith(l, ".tif") || endsWith(l, ".tiff") || endsWith(l, ".png") || endsWith(l, ".dcm"))
    return VolumeFormat::Image;
  std::string head;
  try {
    head = readFilePrefix(path, 348);
  } catch (const InputError&) {
    return VolumeFormat::Raw;  // the raw reader reports the unreadable file
  }
  if (head.compare(0, 7, "NRRD000") == 0) return VolumeFormat::Nrrd;
  if (head.size() >= 348 && std::memcmp(head.data() + 344, "n+1", 4) == 0) return VolumeFormat::Nifti;
  if (head.compare(0, 10, "ObjectType") == 0 || head.compare(0, 5, "NDims") == 0) return VolumeFormat::MetaImage;
  return VolumeFormat::Raw;
}

static const char* formatName(VolumeFormat f) {
  switch (f) {
    case VolumeFormat::Raw: return "raw";
    case VolumeFormat::Sidecar: return "JSON sidecar";
    case VolumeFormat::Nrrd: return "NRRD";
    case VolumeFormat::Nifti: return "NIfTI";
    case VolumeFormat::MetaImage: return "MetaImage";
    case VolumeFormat::Image: return "image";
    case VolumeFormat::ImageStack: return "image stack";
  }
  return "?";
}

static DataDesc dataDescFromFlags(const std::string& path, const RawFlags& f) {
  if (f.dims.empty() || f.dtype.empty())
    throw InputError(fmt("'", path, "': a raw file needs --dims X,Y,Z and --dtype (or a .json sidecar)"));
  DataDesc d;
  d.header = d.path = path;
  const glm::dvec3 dims = parseVec3(f.dims, "--dims");
  for (int a = 0; a < 3; ++a) {
    if (dims[a] != std::floor(dims[a]) || std::fabs(dims[a]) > 9e18)
      throw InputError(fmt("--dims '", f.dims, "': expected whole numbers"));
    d.info.dims[a] = int64_t(dims[a]);
  }
  d.type = parseFileType(f.dtype, "--dtype");
  d.info.dtype = deviceTypeFor(d.type, false);
  d.offset = f.header_bytes;
  d.big_endian = f.big_endian;
  validateVolumeInfo(d.info, path);
  return d;
}

namespace {

// A RegionReader with its grid's spacing and origin replaced (--spacing, --origin).
class PlacedReader : public RegionReader {
 public:
  PlacedReader(std::unique_ptr<RegionReader> in, const VolumeInfo& info) : in_(std::move(in)), info_(info) {}
  const VolumeInfo& info() const override { return info_; }
  void readBox(const Box3& box, std::byte* out) const override { in_->readBox(box, out); }
  std::string describe() const override { return in_->describe(); }
  const SampleReader* sampleReader() const override { return in_->sampleReader(); }

 private:
  std::unique_ptr<RegionReader> in_;
  VolumeInfo info_;
};

}  // namespace

std::unique_ptr<RegionReader> openVolume(const std::string& path, const RawFlags& flags) {
  std::error_code ec;
  const VolumeFormat f = detectFormat(path);
  if (f != VolumeFormat::ImageStack && !fs::exists(path, ec))
    throw InputError(fmt("'", path, "': no such file or directory"));
  if (f == VolumeFormat::Raw) {
    DataDesc d = dataDescFromFlags(path, flags);
    if (!flags.spacing.empty()) d.info.spacing = parseVec3(flags.spacing, "--spacing");
    if (!flags.origin.empty()) d.info.origin = parseVec3(flags.origin, "--origin");
    return openDataDesc(d);
  }
  if (!flags.dims.empty() || !flags.dtype.empty() || flags.header_bytes != 0 || flags.big_endian)
    throw InputError(fmt("'", path, "': --dims, --dtype, --header and --big-endian describe raw files only (this is a ",
                         formatName(f), " input, whose header says them)"));
  std::unique_ptr<RegionReader> r;
  switch (f) {
    case VolumeFormat::Sidecar: r = openDataDesc(readRawSidecarData(path)); break;
    case VolumeFormat::Nrrd: r = openNrrd(path); break;
    case VolumeFormat::Nifti: r = openNifti(path); break;
    case VolumeFormat::MetaImage: r = openMetaImage(path); break;
    case VolumeFormat::Image:
    case VolumeFormat::ImageStack:
      if (endsWith(lowered(path), ".dcm") && !imageFormatAvailable("dicom"))
        throw InputError(fmt(path, ": this OpenImageIO has no DICOM reader (expected TIFF or PNG slices)"));
      r = openImageStack(path);
      break;
    case VolumeFormat::Raw: break;
  }
  if (flags.spacing.empty() && flags.origin.empty()) return r;
  VolumeInfo v = r->info();
  if (!flags.spacing.empty()) v.spacing = parseVec3(flags.spacing, "--spacing");
  if (!flags.origin.empty()) v.origin = parseVec3(flags.origin, "--origin");
  validateVolumeInfo(v, path);
  return std::make_unique<PlacedReader>(std::move(r), v);
}

}  // namespace clvr
