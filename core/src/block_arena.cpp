#include "blockflow/block_arena.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <new>

#include "blockflow/block.h"
#include "prefault.h"

namespace blockflow {
namespace {

thread_local BlockArena* current_arena = nullptr;

constexpr std::size_t kChunkBytes = std::size_t{1} << 16;

// Just before every block: its arena, or null for the heap, so that delete can give it back
// there. Eight bytes: in an arena, blocks lie as close as their alignment allows (a scalar
// Gain and its header fill 48 bytes), and a run streams them from memory at every pass.
// A heap block also keeps its alignment, in the eight bytes before that.
struct Header {
  BlockArena* arena;
};
static_assert(sizeof(Header) == 8 && alignof(Header) <= 8);

// Room before a heap block: its alignment and its header, the block still aligned.
std::size_t heap_space(std::size_t alignment) {
  return std::max(2 * sizeof(Header), alignment);
}

Header* header_of(void* object) {
  return static_cast<Header*>(object) - 1;
}

std::size_t* heap_alignment_of(void* object) {
  return reinterpret_cast<std::size_t*>(header_of(object)) - 1;
}

}  // namespace

BlockArena::Handle::Handle() : arena_(new BlockArena) {}

BlockArena::Handle::~Handle() {
  if (arena_ != nullptr) drop(arena_);
}

BlockArena::Handle& BlockArena::Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    if (arena_ != nullptr) drop(arena_);
    arena_ = other.arena_;
    other.arena_ = nullptr;
  }
  return *this;
}

BlockArena::Scope::Scope(BlockArena* arena) : previous_(current_arena) {
  current_arena = arena;
}

BlockArena::Scope::~Scope() {
  current_arena = previous_;
}

void* BlockArena::take(std::size_t size, std::size_t alignment) {
  // Where the object goes after `used` bytes of `chunk`: aligned, its header just before it
  // (in the padding its alignment leaves, if any).
  const auto object_at = [alignment](const Chunk& chunk, std::size_t used) {
    const auto base = reinterpret_cast<std::uintptr_t>(chunk.bytes.get());
    return (base + used + sizeof(Header) + alignment - 1) / alignment * alignment - base;
  };
  if (!chunks_.empty()) {
    const std::size_t at = object_at(chunks_.back(), used_);
    if (at + size <= chunks_.back().size) {
      used_ = at + size;
      return chunks_.back().bytes.get() + at;
    }
  }
  // Each chunk twice the one before, up to 64 times the first: a model of 10^5 blocks takes
  // few chunks, one of ten blocks no more memory than it did. Made present at once when
  // large (prefault.h), then zeroed as before: a block's member it forgets to set reads 0,
  // not what the heap held.
  const std::size_t grown = kChunkBytes << std::min<std::size_t>(chunks_.size(), 6);
  const std::size_t bytes = std::max(grown, size + sizeof(Header) + alignment);
  std::unique_ptr<std::byte[]> chunk(new std::byte[bytes]);
  detail::prefault(chunk.get(), bytes);
  std::fill_n(chunk.get(), bytes, std::byte{0});
  chunks_.push_back({std::move(chunk), bytes});
  const std::size_t at = object_at(chunks_.back(), 0);
  used_ = at + size;
  return chunks_.back().bytes.get() + at;
}

void* BlockArena::allocate(std::size_t size, std::size_t alignment) {
  alignment = std::max(alignment, alignof(Header));
  void* object = nullptr;
  BlockArena* arena = current_arena;
  if (arena != nullptr) {
    object = arena->take(size, alignment);
    arena->references_.fetch_add(1, std::memory_order_relaxed);
  } else {
    const std::size_t space = heap_space(alignment);
    auto* start =
        static_cast<std::byte*>(::operator new(space + size, std::align_val_t(alignment)));
    object = start + space;
    *heap_alignment_of(object) = alignment;
  }
  *header_of(object) = {arena};
  return object;
}

void BlockArena::release(void* object) noexcept {
  if (object == nullptr) return;
  const Header header = *header_of(object);
  if (header.arena != nullptr) {
    drop(header.arena);  // the memory goes with the arena
  } else {
    const std::size_t alignment = *heap_alignment_of(object);
    ::operator delete(static_cast<std::byte*>(object) - heap_space(alignment),
                      std::align_val_t(alignment));
  }
}

void BlockArena::drop(BlockArena* arena) noexcept {
  if (arena->references_.fetch_sub(1, std::memory_order_acq_rel) == 1) delete arena;
}

// --- Block's allocation functions (inherited from detail::ArenaAllocated) ----------------

void* detail::ArenaAllocated::operator new(std::size_t size) {
  return BlockArena::allocate(size, __STDCPP_DEFAULT_NEW_ALIGNMENT__);
}

void* detail::ArenaAllocated::operator new(std::size_t size, std::align_val_t alignment) {
  return BlockArena::allocate(size, static_cast<std::size_t>(alignment));
}

void detail::ArenaAllocated::operator delete(void* object) noexcept {
  BlockArena::release(object);
}

void detail::ArenaAllocated::operator delete(void* object, std::align_val_t) noexcept {
  BlockArena::release(object);
}

}  // namespace blockflow
