// Renders a volume (a store or any input; the built-in demo without one)
// with clvr's C++ API and writes a PNG:  render_volume OUT.png [INPUT]
#include <clvr/clvr.h>

#include <iostream>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: render_volume OUT.png [INPUT]\n";
    return 2;
  }
  try {
    const clvr::Volume volume = argc > 2 ? clvr::Volume::open(argv[2]) : clvr::Volume::demo();
    const clvr::Options settings{{"size", "96x64"}, {"orbit", "40,25"}, {"device-mem", "64M"}};
    clvr::Stats stats;
    const clvr::Image image = clvr::render(volume, settings, &stats);
    clvr::saveImage(argv[1], image, settings);
    std::cout << "rendered " << image.width << "x" << image.height << " from " << stats.blocks_rendered
              << " blocks on " << stats.device << "\n";
  } catch (const clvr::Error& e) {
    std::cerr << "render_volume: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
