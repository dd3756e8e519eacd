/// @file buffers.h
/// @brief Internal: what Workspace and GpfWorkspace share, their buffers behind a pointer.
#pragma once

#include <memory>

namespace plane_ground::detail {

/// A `Data` (defined inside the library, incomplete here) owned through a pointer, so that the
/// installed headers carry none of a workspace's buffers. Copies and moved-from objects start empty
/// (the buffers are a cache that the next call refills). Instantiated in the library for each
/// workspace's data (src/core/buffers_impl.h).
template <typename Data>
class Buffers {
 public:
  Buffers();
  ~Buffers();
  Buffers(const Buffers& other);
  Buffers& operator=(const Buffers& other);
  Buffers(Buffers&& other) noexcept;
  Buffers& operator=(Buffers&& other) noexcept;

  /// The buffers, created when missing (moved from).
  Data& data();
  /// The buffers, or nullptr when there are none.
  const Data* get() const { return data_.get(); }

 private:
  std::unique_ptr<Data> data_;
};

}  // namespace plane_ground::detail
