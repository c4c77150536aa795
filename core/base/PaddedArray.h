#pragma once
// A fixed-size, 64-byte aligned array whose start is staggered within a 4 KiB page.
//
// Large allocations come from mmap and all start at the same offset within a page; loops that read
// several such arrays at the same index then hit 4 KiB aliasing in the load/store buffers. Each
// array of a structure of arrays takes a different `slot`, which shifts its start by slot * 320
// bytes (mod 4 KiB), so no two fields of one structure share a page offset.

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace jetpick {

template <class T>
class PaddedArray {
    static_assert(std::is_trivially_copyable_v<T>, "PaddedArray holds plain numbers");

  public:
    PaddedArray() = default;
    PaddedArray(size_t n, int slot, T value = T{}) { assign(n, slot, value); }
    ~PaddedArray() { std::free(mRaw); }
    PaddedArray(const PaddedArray& o) { copyFrom(o); }
    PaddedArray& operator=(const PaddedArray& o) {
        if (this != &o) copyFrom(o);
        return *this;
    }
    PaddedArray(PaddedArray&& o) noexcept { swap(o); }
    PaddedArray& operator=(PaddedArray&& o) noexcept {
        swap(o);
        return *this;
    }

    void assign(size_t n, int slot, T value = T{}) {
        std::free(mRaw);
        mSlot = slot;
        const size_t stagger = (static_cast<size_t>(slot) * 320u) % 4096u;
        const size_t bytes = n * sizeof(T) + stagger + 64;
        mRaw = std::aligned_alloc(4096, ((bytes + 4095) / 4096) * 4096);
        if (!mRaw) throw std::bad_alloc();
        mData = reinterpret_cast<T*>(static_cast<char*>(mRaw) + stagger);
        mSize = n;
        for (size_t i = 0; i < n; ++i) mData[i] = value;
    }
    void fill(T value) {
        for (size_t i = 0; i < mSize; ++i) mData[i] = value;
    }

    T* data() { return mData; }
    const T* data() const { return mData; }
    size_t size() const { return mSize; }
    size_t bytes() const { return mSize * sizeof(T); }
    T& operator[](size_t i) { return mData[i]; }
    const T& operator[](size_t i) const { return mData[i]; }

  private:
    void copyFrom(const PaddedArray& o) {
        assign(o.mSize, o.mSlot);
        if (o.mSize) std::memcpy(mData, o.mData, o.mSize * sizeof(T));
    }
    void swap(PaddedArray& o) noexcept {
        std::swap(mRaw, o.mRaw);
        std::swap(mData, o.mData);
        std::swap(mSize, o.mSize);
        std::swap(mSlot, o.mSlot);
    }
    void* mRaw = nullptr;
    T* mData = nullptr;
    size_t mSize = 0;
    int mSlot = 0;
};

} // namespace jetpick
