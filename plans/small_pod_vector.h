// A vector of trivially copyable values with inline storage for the first N, for the
// exact plan engine's many tiny polynomials (positive_polynomial.h, plan_exact.cc).
// boost::container::small_vector, which it replaces there, goes through allocator and
// move machinery for every copy, move and push_back; with plain old data a copy is a
// memcpy and a move of heap storage is a pointer swap. In the control-dense 10,000-node
// benchmark plans those container operations were a third of the time.
#ifndef SELFASSESS_PLANS_SMALL_POD_VECTOR_H_
#define SELFASSESS_PLANS_SMALL_POD_VECTOR_H_

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <new>
#include <type_traits>

namespace selfassess::internal {

// The subset of std::vector the engine uses: contiguous storage (iterators are
// pointers), push_back, insert and erase, assign, resize (new elements value-initialised,
// that is zero), reserve, clear, comparison. Growth doubles; memory is released only
// by destruction. Not thread-safe (a value type, like std::vector).
template <typename T, std::size_t N>
class SmallPodVector {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
  static_assert(N >= 1);

 public:
  using value_type = T;
  using size_type = std::size_t;
  using iterator = T*;
  using const_iterator = const T*;
  using reference = T&;
  using const_reference = const T&;

  SmallPodVector() = default;
  SmallPodVector(std::initializer_list<T> values) {
    assign(values.begin(), values.end());
  }
  SmallPodVector(const SmallPodVector& other) { assign(other.begin(), other.end()); }
  SmallPodVector(SmallPodVector&& other) noexcept { Steal(other); }
  SmallPodVector& operator=(const SmallPodVector& other) {
    if (this != &other) assign(other.begin(), other.end());
    return *this;
  }
  SmallPodVector& operator=(SmallPodVector&& other) noexcept {
    if (this != &other) {
      Release();
      Steal(other);
    }
    return *this;
  }
  ~SmallPodVector() { Release(); }

  T* data() { return data_; }
  const T* data() const { return data_; }
  size_type size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_type capacity() const { return capacity_; }
  iterator begin() { return data_; }
  iterator end() { return data_ + size_; }
  const_iterator begin() const { return data_; }
  const_iterator end() const { return data_ + size_; }
  T& operator[](size_type i) { return data_[i]; }
  const T& operator[](size_type i) const { return data_[i]; }
  T& front() { return data_[0]; }
  const T& front() const { return data_[0]; }
  T& back() { return data_[size_ - 1]; }
  const T& back() const { return data_[size_ - 1]; }

  void clear() { size_ = 0; }
  void reserve(size_type capacity) {
    if (capacity > capacity_) Grow(capacity);
  }
  void resize(size_type size) { resize(size, T{}); }
  void resize(size_type size, const T& value) {
    reserve(size);
    std::fill(data_ + std::min(size, size_), data_ + size, value);
    size_ = size;
  }
  void assign(size_type size, const T& value) {
    size_ = 0;
    resize(size, value);
  }
  // REQUIRES: the range is not in this vector (as for insert).
  template <std::forward_iterator It>
  void assign(It first, It last) {
    size_ = 0;
    insert(end(), first, last);
  }
  void push_back(const T& value) {
    if (size_ == capacity_) {
      const T copy = value;  // `value` may live in this vector's storage
      Grow(2 * capacity_);
      data_[size_++] = copy;
      return;
    }
    data_[size_++] = value;
  }
  // Inserts [first, last) before `position`. REQUIRES: the range is not in this vector.
  template <std::forward_iterator It>
  iterator insert(const_iterator position, It first, It last) {
    const auto offset = static_cast<size_type>(position - data_);
    const auto count = static_cast<size_type>(std::distance(first, last));
    if (size_ + count > capacity_) Grow(std::max(size_ + count, 2 * capacity_));
    T* at = data_ + offset;
    if (offset < size_) std::memmove(at + count, at, (size_ - offset) * sizeof(T));
    std::copy(first, last, at);
    size_ += count;
    return at;
  }
  iterator erase(const_iterator first, const_iterator last) {
    T* at = data_ + (first - data_);
    const auto count = static_cast<size_type>(last - first);
    std::memmove(at, at + count,
                 static_cast<size_type>(end() - (at + count)) * sizeof(T));
    size_ -= count;
    return at;
  }

  friend bool operator==(const SmallPodVector& a, const SmallPodVector& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  bool OnHeap() const { return data_ != inline_; }
  void Grow(size_type capacity) {
    T* grown = static_cast<T*>(::operator new(capacity * sizeof(T)));
    if (size_ > 0) std::memcpy(grown, data_, size_ * sizeof(T));
    Release();
    data_ = grown;
    capacity_ = capacity;
  }
  void Release() {
    if (OnHeap()) ::operator delete(data_);
    data_ = inline_;
    capacity_ = N;
  }
  // Takes other's elements (its heap block, or a copy of its inline ones); other is left
  // empty and inline. REQUIRES: this is empty and inline.
  void Steal(SmallPodVector& other) {
    if (other.OnHeap()) {
      data_ = other.data_;
      capacity_ = other.capacity_;
    } else if (other.size_ > 0) {
      std::memcpy(inline_, other.inline_, other.size_ * sizeof(T));
    }
    size_ = other.size_;
    other.data_ = other.inline_;
    other.size_ = 0;
    other.capacity_ = N;
  }

  T* data_ = inline_;
  size_type size_ = 0;
  size_type capacity_ = N;
  T inline_[N];
};

}  // namespace selfassess::internal

#endif  // SELFASSESS_PLANS_SMALL_POD_VECTOR_H_
