// Projection-mode kernels: built once per renderer, enqueued per block.
#include "render/opencl/projection_pass.h"

#include "render/scene/projection.h"
#include "shared/projection.h"
#include "util/error.h"

namespace clvr {

ProjectionPass::ProjectionPass(DeviceContext& dev, RenderMode mode, KernelVariant variant,
                               const std::string& cast_defines)
    : dev_(dev), mode_(mode), variant_(variant), local_(dev.limits().max_work_group >= 64 ? 8 : 1) {
  const std::string m = fmt("-DPROJECT_MODE=", projectionKernelMode(mode));
  project_ = cl::Kernel(dev.program(projectionProgram(variant), cast_defines + " " + m), "project_block");
  const cl::Program& frame = dev.program("project_merge", m);
  merge_ = cl::Kernel(frame, "project_merge");
  needed_ = cl::Kernel(frame, "project_needed");
  resolve_ = cl::Kernel(frame, "project_resolve");
}

cl_float4 ProjectionPass::emptyPixel() const {
  return cl_float4{{clvr_project_identity(projectionKernelMode(mode_)), 0.0f, 0.0f, 0.0f}};
}

void ProjectionPass::clear(cl::Buffer& frame, uint64_t pixels) {
  dev_.queue().enqueueFillBuffer(frame, emptyPixel(), 0, pixels * 16);
}

void ProjectionPass::cast(const ClvrCamera& cam, const ClvrBlock& blk, cl::Memory& voxels, float bound,
                          cl::Buffer& frame, cl::Buffer& cells, cl::Buffer& block_image, cl::Buffer& counters,
                          cl::Buffer& contributed, cl::Event* done) {
  project_.setArg(0, cam);
  project_.setArg(1, blk);
  project_.setArg(2, voxels);
  project_.setArg(3, cl_float(bound));
  project_.setArg(4, frame);
  project_.setArg(5, cells);
  project_.setArg(6, block_image);
  project_.setArg(7, counters);
  project_.setArg(8, contributed);
  const KernelLaunch launch = kernelLaunch(variant_, blk.footprint.z, blk.footprint.w, local_);
  dev_.queue().enqueueNDRangeKernel(project_, cl::NullRange, launch.global, launch.local, nullptr, done);
}

void ProjectionPass::merge(const Footprint& fp, int width, cl::Buffer& block_image, cl::Buffer& frame,
                           cl::Event* done) {
  merge_.setArg(0, cl_int4{{fp.x0, fp.y0, fp.w, fp.h}});
  merge_.setArg(1, cl_int(width));
  merge_.setArg(2, block_image);
  merge_.setArg(3, frame);
  dev_.queue().enqueueNDRangeKernel(merge_, cl::NullRange,
                                    coveringRange(size_t(fp.w), size_t(fp.h), local_),
                                    cl::NDRange(local_, local_), nullptr, done);
}

void ProjectionPass::testNeeded(const ClvrCamera& cam, const float* lo, const float* hi, float step,
                                const Footprint& fp, float bound, cl::Buffer& frame, cl::Buffer& needed, int index) {
  needed_.setArg(0, cam);
  needed_.setArg(1, cl_float4{{lo[0], lo[1], lo[2], 0.0f}});
  needed_.setArg(2, cl_float4{{hi[0], hi[1], hi[2], 0.0f}});
  needed_.setArg(3, cl_float(step));
  needed_.setArg(4, cl_int4{{fp.x0, fp.y0, fp.w, fp.h}});
  needed_.setArg(5, cl_float(bound));
  needed_.setArg(6, frame);
  needed_.setArg(7, needed);
  needed_.setArg(8, cl_int(index));
  dev_.queue().enqueueNDRangeKernel(needed_, cl::NullRange,
                                    coveringRange(size_t(fp.w), size_t(fp.h), local_),
                                    cl::NDRange(local_, local_));
}

void ProjectionPass::resolve(cl::Buffer& frame, uint64_t pixels, cl::Buffer& tf, const TfTable& table) {
  CLVR_CHECK(!table.preintegrated && pixels < (uint64_t(1) << 31));
  resolve_.setArg(0, cl_int(pixels));
  resolve_.setArg(1, tf);
  resolve_.setArg(2, cl_int(table.size));
  resolve_.setArg(3, cl_float(table.lo));
  resolve_.setArg(4, cl_float(table.scale));
  resolve_.setArg(5, frame);
  const size_t group = 64;
  dev_.queue().enqueueNDRangeKernel(resolve_, cl::NullRange, cl::NDRange(roundUpToMultiple(size_t(pixels), group)),
                                    cl::NDRange(dev_.limits().max_work_group >= group ? group : 1));
}

}  // namespace clvr
