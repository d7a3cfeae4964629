// A buffer for the FFT lag search's vectors of lanes. Internal.
#ifndef BODYSCHEMA_SRC_CORE_ALIGNED_BUFFER_HPP_
#define BODYSCHEMA_SRC_CORE_ALIGNED_BUFFER_HPP_

#include <cstddef>
#include <cstring>
#include <memory>
#include <new>

namespace bodyschema::internal {

// Memory on 64-byte boundaries, zeroed, for vectors of lanes. (A
// std::vector<Lanes> would not be aligned: GCC drops a type's attributes in a
// template argument, alignment included.)
class AlignedBuffer {
 public:
  void Assign(size_t bytes) {
    if (bytes > capacity_) {
      data_.reset(::operator new(bytes, std::align_val_t(64)));
      capacity_ = bytes;
    }
    std::memset(data_.get(), 0, bytes);
  }
  void* data() const { return data_.get(); }

 private:
  struct Free {
    void operator()(void* p) const { ::operator delete(p, std::align_val_t(64)); }
  };
  std::unique_ptr<void, Free> data_;
  size_t capacity_ = 0;
};

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_ALIGNED_BUFFER_HPP_
