// read_kitti_bin() on arbitrary bytes: a scan of size / 16 points, or std::runtime_error.
#include <stdexcept>

#include <plane_ground/io/scans.h>

#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = plane_ground::fuzz::bytes_as_file(data, size, ".bin");
  try {
    const plane_ground::io::KittiScan scan = plane_ground::io::read_kitti_bin(path);
    plane_ground::fuzz::check(size % 16 == 0 && scan.size() == size / 16, "accepted a bad size");
  } catch (const std::runtime_error&) {
    plane_ground::fuzz::check(size % 16 != 0, "rejected a whole number of points");
  }
  return 0;
}
