// Internal: the definitions of detail::Buffers (include/plane_ground/buffers.h), for the files that
// instantiate it with a complete Data.
#pragma once

#include <memory>

#include <plane_ground/buffers.h>

namespace plane_ground::detail {

template <typename Data>
Buffers<Data>::Buffers() : data_(std::make_unique<Data>()) {}
template <typename Data>
Buffers<Data>::~Buffers() = default;
template <typename Data>
Buffers<Data>::Buffers(const Buffers&) : Buffers() {}
template <typename Data>
Buffers<Data>& Buffers<Data>::operator=(const Buffers&) {
  return *this;  // keeps its own buffers
}
template <typename Data>
Buffers<Data>::Buffers(Buffers&&) noexcept = default;
template <typename Data>
Buffers<Data>& Buffers<Data>::operator=(Buffers&&) noexcept = default;
template <typename Data>
Data& Buffers<Data>::data() {
  if (!data_) data_ = std::make_unique<Data>();
  return *data_;
}

}  // namespace plane_ground::detail
