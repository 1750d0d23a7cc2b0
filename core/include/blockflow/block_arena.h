// Where a compiled model's blocks live: side by side, in the order they were made. A run
// calls every block at every step and reads its vtable pointer and parameters; with 100 000
// blocks scattered over the heap by their factories, each call would wait on a cache miss.
//
// Block's own operator new places a block in the arena of the Scope open on its thread
// (the compiler opens one around each factory call), else on the heap; a block's author
// writes std::make_unique as usual. The arena lives as long as its last block and its
// Handle.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

class BlockArena {
 public:
  // Owns a new arena, shared with the blocks made in it.
  class Handle {
   public:
    Handle();
    ~Handle();
    Handle(Handle&& other) noexcept : arena_(other.arena_) { other.arena_ = nullptr; }
    Handle& operator=(Handle&& other) noexcept;
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    BlockArena* get() const { return arena_; }

   private:
    BlockArena* arena_;
  };

  // While it lives, blocks made on this thread go into `arena`.
  class Scope {
   public:
    explicit Scope(BlockArena* arena);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    BlockArena* previous_;
  };

  // Block's allocation functions.
  static void* allocate(std::size_t size, std::size_t alignment);
  static void release(void* object) noexcept;

 private:
  BlockArena() = default;
  void* take(std::size_t size, std::size_t alignment);
  static void drop(BlockArena* arena) noexcept;

  struct Chunk {
    std::unique_ptr<std::byte[]> bytes;
    std::size_t size = 0;
  };
  std::vector<Chunk> chunks_;
  std::size_t used_ = 0;             // in the last chunk
  std::atomic<long> references_{1};  // the handle and each live block
};

}  // namespace blockflow

BLOCKFLOW_API_END
