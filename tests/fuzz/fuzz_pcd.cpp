// read_cloud() on arbitrary .pcd bytes (every DATA kind, lying headers, corrupt LZF): a cloud
// whose x, y, z match its shape, or std::runtime_error naming the file.
#include <stdexcept>
#include <string>

#include <pcl/console/print.h>

#include <plane_ground/io/clouds.h>

#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using plane_ground::fuzz::check;
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // PCL logs every bad header
    return true;
  }();
  (void)quiet;
  const std::string path = plane_ground::fuzz::bytes_as_file(data, size, ".pcd");
  try {
    const plane_ground::io::LoadedCloud cloud = plane_ground::io::read_cloud(path);
    const std::size_t n = static_cast<std::size_t>(cloud.fields.width) * cloud.fields.height;
    check(n > 0 && cloud.xyz.size() == n, "point count differs from width x height");
    check(cloud.fields.data.size() >= n * cloud.fields.point_step, "data shorter than the points");
  } catch (const std::runtime_error& e) {
    check(std::string(e.what()).find(path) != std::string::npos, "error does not name the file");
  }
  return 0;
}
