// Writes a large raw uint8 volume fast, for the larger-than-RAM benchmark:
// a procedural pattern (a soft ball plus a lattice of thin plates) computed
// row by row from per-axis tables and written in slabs of ~64 MiB, so the
// tool itself needs ~64 MiB however large the volume is.
//   make_volume OUT.raw NX NY NZ
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tool_args.h"

int main(int argc, char** argv) {
  std::string out;
  int64_t nx = 0, ny = 0, nz = 0;
  CLI::App app("Writes a procedural uint8 raw volume of NX x NY x NZ samples (for the big-volume benchmarks).",
               "make_volume");
  app.add_option("out", out, "the raw file to create (must not exist)")->required();
  app.add_option("nx", nx, "samples along x")->required()->check(CLI::Range(int64_t(1), int64_t(1) << 24));
  app.add_option("ny", ny, "samples along y")->required()->check(CLI::Range(int64_t(1), int64_t(1) << 24));
  app.add_option("nz", nz, "samples along z")->required()->check(CLI::Range(int64_t(1), int64_t(1) << 24));
  if (const auto stop = clvr::parseToolArgs(app, argc, argv)) return *stop;
  const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    std::perror(out.c_str());
    return 1;
  }
  // Squared distances from the centre, scaled so the ball's surface is 2^20.
  const auto table = [](int64_t n) {
    std::vector<uint64_t> t(static_cast<size_t>(n));
    const double c = 0.5 * double(n - 1), r = 0.45 * double(n);
    for (int64_t i = 0; i < n; ++i) t[size_t(i)] = uint64_t((double(i) - c) * (double(i) - c) / (r * r) * 1048576.0);
    return t;
  };
  const auto tx = table(nx), ty = table(ny), tz = table(nz);
  const int64_t slab = std::max<int64_t>(1, (64ll << 20) / (nx * ny));
  std::vector<uint8_t> buf(static_cast<size_t>(nx * ny * std::min(slab, nz)));
  const auto t0 = std::chrono::steady_clock::now();
  for (int64_t z0 = 0; z0 < nz; z0 += slab) {
    const int64_t z1 = std::min(nz, z0 + slab);
    uint8_t* p = buf.data();
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = 0; y < ny; ++y) {
        const uint64_t row = ty[size_t(y)] + tz[size_t(z)];
        const bool plate_yz = (y % 256) < 3 || (z % 256) < 3;
        for (int64_t x = 0; x < nx; ++x) {
          const uint64_t r2 = row + tx[size_t(x)];
          // Ball: 255 at the centre falling to 40 at its surface; plates: 90.
          uint8_t v = r2 < 1048576 ? uint8_t(255 - (r2 * 215 >> 20)) : 0;
          if (plate_yz || (x % 256) < 3) v = v > 90 ? v : 90;
          *p++ = v;
        }
      }
    const size_t n = size_t(p - buf.data());
    for (size_t done = 0; done < n;) {
      const ssize_t w = ::write(fd, buf.data() + done, n - done);
      if (w < 0) {
        std::perror("make_volume: write");
        return 1;
      }
      done += size_t(w);
    }
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::perror("make_volume: fsync/close");
    return 1;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double bytes = double(nx) * double(ny) * double(nz);
  std::printf("make_volume: wrote %s: %lldx%lldx%lld uint8, %.0f bytes in %.1f s (%.0f MB/s)\n", out.c_str(),
              (long long)nx, (long long)ny, (long long)nz, bytes, s, bytes / s / 1e6);
  return 0;
}
