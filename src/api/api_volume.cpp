// clvr::Volume: a store, any input, the demo or a view of memory.
#include "api/api_errors.h"
#include "api/input_flags.h"
#include "api/volume_impl.h"
#include "api/render_flags.h"
#include "store/memory_source.h"
#include "util/byte_size.h"
#include "util/error.h"

namespace clvr {
namespace {

DType toDType(SampleType t) {
  switch (t) {
    case SampleType::UInt8: return DType::U8;
    case SampleType::UInt16: return DType::U16;
    case SampleType::Int16: return DType::I16;
    case SampleType::Float32: return DType::F32;
  }
  return DType::U8;
}

SampleType toSampleType(DType t) {
  switch (t) {
    case DType::U8: return SampleType::UInt8;
    case DType::U16: return SampleType::UInt16;
    case DType::I16: return SampleType::Int16;
    case DType::F32: return SampleType::Float32;
  }
  return SampleType::UInt8;
}

}  // namespace

Volume Volume::open(const std::string& path, const Options& input) {
  return translateErrors([&] {
    // --host-mem decides whether a file is decoded into memory (input_source.h).
    FlagList flags;
    uint64_t host_mem = RenderSettings{}.host_mem;
    for (const auto& [name, text] : input.items()) {
      if (canonicalFlag(name) == "host-mem") host_mem = parseBytes(text, "--host-mem");
      else flags.emplace_back(name, text);
    }
    if (path.empty()) throw InputError("render: give an input (store, volume file, image slices) or --demo");
    auto impl = std::make_shared<Impl>();
    impl->input = openInput(path, parseInputFlags(flags, false), host_mem);
    return Volume(std::move(impl));
  });
}

Volume Volume::demo() {
  return translateErrors([&] {
    auto impl = std::make_shared<Impl>();
    impl->input.mode = InputMode::Memory;
    impl->input.levels.push_back(openDemo());
    impl->demo = true;
    return Volume(std::move(impl));
  });
}

Volume Volume::view(const void* samples, SampleType type, const std::array<int64_t, 3>& dims,
                    const std::array<double, 3>& spacing, const std::array<double, 3>& origin) {
  return translateErrors([&] {
    if (!samples) throw InputError("memory volume: no samples (null pointer)");
    VolumeInfo v;
    v.dims = {dims[0], dims[1], dims[2]};
    v.dtype = toDType(type);
    v.spacing = {spacing[0], spacing[1], spacing[2]};
    v.origin = {origin[0], origin[1], origin[2]};
    auto impl = std::make_shared<Impl>();
    // 32^3 bricks with 2 ghosts, as an input file read in place: the same
    // data renders identically from memory and from a file.
    impl->input.mode = InputMode::Memory;
    impl->input.levels.push_back(
        std::make_unique<MemorySource>(static_cast<const std::byte*>(samples), v, kInputBrick, 2));
    impl->view = samples;
    return Volume(std::move(impl));
  });
}

VolumeDescription Volume::description() const {
  const VolumeInfo& v = impl_->input.levels[0]->info();
  VolumeDescription d;
  d.dims = {v.dims[0], v.dims[1], v.dims[2]};
  d.type = toSampleType(v.dtype);
  d.spacing = {v.spacing.x, v.spacing.y, v.spacing.z};
  d.origin = {v.origin.x, v.origin.y, v.origin.z};
  d.levels = int(impl_->input.levels.size());
  d.name = impl_->input.levels[0]->describe();
  return d;
}

const void* Volume::samples() const { return impl_->view; }

std::vector<std::string> Volume::notes() const { return impl_->input.notes; }

}  // namespace clvr
