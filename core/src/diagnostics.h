// compile()'s faults, collected so that one failure lists all of them.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <string>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include "blockflow/error.h"

namespace blockflow::detail {

// The faults found so far, for one DiagramError at a phase boundary: each on its own line
// `FILE:LINE: error: MESSAGE`, in file order (the command line's first, then by file, then
// by line; in the order found within a line), at most kMaxListed of them, then
// `FILE: error: … and N more errors` (the file of the last one listed). Its where() is the
// first listed. A fault found twice (the same place and text) is counted once.
class Diagnostics {
 public:
  static constexpr std::size_t kMaxListed = 20;

  void add(SourceLocation where, std::string message) {
    // One line each: an expression quoted from a multi-line attribute keeps its line ends.
    std::replace(message.begin(), message.end(), '\n', ' ');
    if (!seen_.insert(where.to_string() + ": " + message).second) return;
    Fault fault{std::move(where), std::move(message), found_++};
    if (listed_.size() == kMaxListed) {
      ++unlisted_;
      if (!before(fault, listed_.back())) return;
      listed_.pop_back();
    }
    listed_.insert(std::upper_bound(listed_.begin(), listed_.end(), fault, before),
                   std::move(fault));
  }
  void add(const DiagramError& error) { add(error.where(), error.message()); }
  // A fault whose message costs (a close match among 10^5 names): composed only if it
  // would be listed, else only counted.
  template <std::invocable Compose>
  void add(SourceLocation where, Compose&& compose) {
    if (!would_list(where)) {
      ++unlisted_;
      ++found_;
      return;
    }
    add(std::move(where), std::string(compose()));
  }
  // Runs `check`; a DiagramError it throws is added. Whether it threw none.
  template <std::invocable Check>
  bool collect(Check&& check) {
    try {
      check();
      return true;
    } catch (const DiagramError& e) {
      add(e);
      return false;
    }
  }

  // Whether a fault at `where`, added now, would be among those listed.
  bool would_list(const SourceLocation& where) const {
    return listed_.size() < kMaxListed || before(Fault{where, {}, found_}, listed_.back());
  }
  // The faults found (listed or not).
  std::size_t size() const { return listed_.size() + unlisted_; }
  bool empty() const { return listed_.empty(); }

  void throw_if_any() const {
    if (listed_.empty()) return;
    std::string text = listed_.front().message;
    for (std::size_t i = 1; i < listed_.size(); ++i) {
      text += '\n';
      text += listed_[i].where.to_string() + ": error: " + listed_[i].message;
    }
    if (unlisted_ > 0) {
      text += '\n';
      text += listed_.back().where.file + ": error: … and " + std::to_string(unlisted_) +
              (unlisted_ == 1 ? " more error" : " more errors");
    }
    throw DiagramError(listed_.front().where, text);
  }

 private:
  struct Fault {
    SourceLocation where;
    std::string message;
    std::size_t found;  // how many were found before it
  };
  static bool before(const Fault& a, const Fault& b) {
    auto key = [](const Fault& f) {
      const bool from_file =
          f.where.line != 0 || f.where.file != SourceLocation::command_line().file;
      return std::tuple<bool, const std::string&, int, std::size_t>(from_file, f.where.file,
                                                                    f.where.line, f.found);
    };
    return key(a) < key(b);
  }

  std::vector<Fault> listed_;  // the first kMaxListed in file order
  std::size_t unlisted_ = 0;
  std::size_t found_ = 0;
  std::unordered_set<std::string> seen_;
};

}  // namespace blockflow::detail
