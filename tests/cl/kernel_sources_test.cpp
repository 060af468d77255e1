// The embedded kernel sources (cmake/embed_kernel.cmake) name their files
// relative to the project root in #line markers: the text, and the program
// and cost-model caches keyed by its hash, are the same in every checkout.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cl/kernel_sources.h"

namespace clvr {
namespace {

TEST(KernelSources, LineMarkersNameFilesRelativeToTheProjectRoot) {
  for (const char* name :
       {"raycast", "raycast_cpu", "composite", "occlusion", "project", "project_cpu", "project_merge", "layout_probe"}) {
    const std::string text = kernelSource(name);
    EXPECT_EQ(text.rfind(std::string("#line 1 \"kernels/") + name + ".cl\"", 0), 0u) << name;
    int markers = 0;
    for (size_t at = text.find("#line "); at != std::string::npos; at = text.find("#line ", at + 1)) {
      const size_t quote = text.find('"', at);
      ASSERT_NE(quote, std::string::npos) << name;
      EXPECT_EQ(text.compare(quote + 1, 8, "kernels/"), 0) << name << ": " << text.substr(at, 80);
      ++markers;
    }
    // composite.cl includes no shared header: its one marker opens it.
    EXPECT_GE(markers, std::strcmp(name, "composite") == 0 ? 1 : 3) << name << ": its file around a shared header";
  }
}

}  // namespace
}  // namespace clvr
