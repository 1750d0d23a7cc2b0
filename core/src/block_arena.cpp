#include "blockflow/block_arena.h"

#include <algorithm>
#include <cstdint>
#include <new>

#include "blockflow/block.h"

namespace blockflow {
namespace {

thread_local BlockArena* current_arena = nullptr;

constexpr std::size_t kChunkBytes = std::size_t{1} << 16;

// Before every block, on the heap or in an arena: where it came from, so that delete can
// give it back there.
struct alignas(16) Header {
  BlockArena* arena;      // null: the heap
  std::size_t alignment;  // the block's, >= alignof(Header)
};
static_assert(sizeof(Header) == 16);

std::size_t header_space(std::size_t alignment) {
  return std::max(sizeof(Header), alignment);
}

Header* header_of(void* object) {
  return static_cast<Header*>(object) - 1;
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
  if (!chunks_.empty()) {
    const std::size_t at = (used_ + alignment - 1) / alignment * alignment;
    if (at + size <= chunks_.back().size) {
      used_ = at + size;
      return chunks_.back().bytes.get() + at;
    }
  }
  // operator new[] of std::byte aligns to __STDCPP_DEFAULT_NEW_ALIGNMENT__ only: room to
  // align the start by hand.
  const std::size_t bytes = std::max(kChunkBytes, size + alignment);
  chunks_.push_back({std::make_unique<std::byte[]>(bytes), bytes});
  const auto base = reinterpret_cast<std::uintptr_t>(chunks_.back().bytes.get());
  const std::size_t at = (alignment - base % alignment) % alignment;
  used_ = at + size;
  return chunks_.back().bytes.get() + at;
}

void* BlockArena::allocate(std::size_t size, std::size_t alignment) {
  alignment = std::max(alignment, alignof(Header));
  const std::size_t space = header_space(alignment);
  std::byte* start = nullptr;
  BlockArena* arena = current_arena;
  if (arena != nullptr) {
    start = static_cast<std::byte*>(arena->take(space + size, alignment));
    arena->references_.fetch_add(1, std::memory_order_relaxed);
  } else {
    start = static_cast<std::byte*>(::operator new(space + size, std::align_val_t(alignment)));
  }
  void* object = start + space;
  *header_of(object) = {arena, alignment};
  return object;
}

void BlockArena::release(void* object) noexcept {
  if (object == nullptr) return;
  const Header header = *header_of(object);
  if (header.arena != nullptr) {
    drop(header.arena);  // the memory goes with the arena
  } else {
    ::operator delete(static_cast<std::byte*>(object) - header_space(header.alignment),
                      std::align_val_t(header.alignment));
  }
}

void BlockArena::drop(BlockArena* arena) noexcept {
  if (arena->references_.fetch_sub(1, std::memory_order_acq_rel) == 1) delete arena;
}

// --- Block's allocation functions --------------------------------------------------------

void* Block::operator new(std::size_t size) {
  return BlockArena::allocate(size, __STDCPP_DEFAULT_NEW_ALIGNMENT__);
}

void* Block::operator new(std::size_t size, std::align_val_t alignment) {
  return BlockArena::allocate(size, static_cast<std::size_t>(alignment));
}

void Block::operator delete(void* object) noexcept {
  BlockArena::release(object);
}

void Block::operator delete(void* object, std::align_val_t) noexcept {
  BlockArena::release(object);
}

}  // namespace blockflow
