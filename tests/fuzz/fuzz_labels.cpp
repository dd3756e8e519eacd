// read_labels() on arbitrary bytes, both formats: one label per 4 (uint32) or 1 (uint8) bytes,
// instance bits stripped, or std::runtime_error.
#include <stdexcept>

#include <plane_ground/io/scans.h>

#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using plane_ground::fuzz::check;
  const std::string path = plane_ground::fuzz::bytes_as_file(data, size, ".label");
  try {
    const auto labels = plane_ground::io::read_labels(path, plane_ground::io::LabelFormat::kUint32);
    check(size % 4 == 0 && labels.size() == size / 4, "uint32: accepted a bad size");
    for (const auto label : labels) check(label <= 0xFFFFu, "uint32: instance bits kept");
  } catch (const std::runtime_error&) {
    check(size % 4 != 0, "uint32: rejected a whole number of labels");
  }
  const auto bytes = plane_ground::io::read_labels(path, plane_ground::io::LabelFormat::kUint8);
  check(bytes.size() == size, "uint8: one label per byte");
  for (std::size_t i = 0; i < size; ++i) check(bytes[i] == data[i], "uint8: value changed");
  return 0;
}
