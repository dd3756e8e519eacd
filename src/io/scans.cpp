#include <plane_ground/io/scans.h>

#include <sys/stat.h>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace plane_ground::io {

namespace {

// Whole file as bytes, with errors that name the file.
std::vector<char> read_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  if (S_ISDIR(info.st_mode)) throw std::runtime_error(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error(path + ": cannot determine the file size");
  in.seekg(0, std::ios::beg);
  std::vector<char> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(bytes.data(), size))
    throw std::runtime_error(path + ": read failed after " + std::to_string(in.gcount()) + " of " +
                             std::to_string(size) + " bytes");
  return bytes;
}

}  // namespace

KittiScan read_kitti_bin(const std::string& path) {
  const std::vector<char> bytes = read_file(path);
  if (bytes.size() % (4 * sizeof(float)) != 0)
    throw std::runtime_error(path + ": size " + std::to_string(bytes.size()) +
                             " bytes is not a multiple of 16 (float32 x, y, z, intensity)");
  KittiScan scan;
  scan.xyzi.resize(bytes.size() / sizeof(float));
  if (!bytes.empty()) std::memcpy(scan.xyzi.data(), bytes.data(), bytes.size());
  return scan;
}

std::vector<std::uint32_t> read_labels(const std::string& path, LabelFormat format) {
  const std::vector<char> bytes = read_file(path);
  std::vector<std::uint32_t> labels;
  if (format == LabelFormat::kUint32) {
    if (bytes.size() % sizeof(std::uint32_t) != 0)
      throw std::runtime_error(path + ": size " + std::to_string(bytes.size()) +
                               " bytes is not a multiple of 4 (uint32 labels)");
    labels.resize(bytes.size() / sizeof(std::uint32_t));
    if (!bytes.empty()) std::memcpy(labels.data(), bytes.data(), bytes.size());
    for (std::uint32_t& label : labels) label &= 0xFFFFu;  // instance id in the upper half
  } else {
    labels.resize(bytes.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) labels[i] = static_cast<unsigned char>(bytes[i]);
  }
  return labels;
}

}  // namespace plane_ground::io
