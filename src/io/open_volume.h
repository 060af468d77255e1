// The one entry point from a path to a volume: openVolume picks the reader
// by extension (else by magic bytes) for raw files, JSON sidecars, NRRD,
// NIfTI-1, MetaImage, TIFF and image-slice stacks (OpenImageIO, DICOM too
// where OIIO reads it), so `clvr convert` and `clvr render` accept them all.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "io/region_reader.h"

namespace clvr {

/// How to read a raw file without a sidecar (the CLI's --dims, --dtype,
/// --spacing, --origin, --header, --big-endian), as given.
struct RawFlags {
  std::string dims, dtype, spacing, origin;
  uint64_t header_bytes = 0;
  bool big_endian = false;
};

/// The formats openVolume recognises.
enum class VolumeFormat { Raw, Sidecar, Nrrd, Nifti, MetaImage, Image, ImageStack };

/// The format of `path`: by extension (.json, .nrrd/.nhdr, .nii/.nii.gz,
/// .mha/.mhd, .tif/.tiff/.png/.dcm), a directory or glob pattern (image
/// stack), else by magic ("NRRD000", NIfTI "n+1" at byte 344, a MetaImage
/// "ObjectType"/"NDims" first key), else raw. Reads at most 348 bytes.
VolumeFormat detectFormat(const std::string& path);

/// Opens `path` as a RegionReader delivering samples of the device type
/// (see converting_reader.h for the value rules). `flags.dims/dtype/header/
/// big_endian` describe raw files only and are an InputError with any other
/// format; `flags.spacing/origin` override what a header says (image slices
/// carry none). Throws InputError naming the file and the problem.
std::unique_ptr<RegionReader> openVolume(const std::string& path, const RawFlags& flags);

}  // namespace clvr
