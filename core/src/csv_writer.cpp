#include "blockflow/csv_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "blockflow/text.h"

namespace blockflow {

namespace {
// Numbers per batch: large enough that the hand-offs cost nothing per row. Up to
// kQueuedBatches (4 MiB) wait for the formatter, so that a spell in which its core is busy
// elsewhere does not stop the run; past that the run waits.
constexpr std::size_t kBatchNumbers = 1 << 14;
constexpr std::size_t kQueuedBatches = 32;
// Texts the run's thread formatted that wait for an older batch: past these, the formatter
// thread is stalled, and the run waits for it rather than pile up text.
constexpr std::size_t kWaitingTexts = 4;
}  // namespace

// A column's last number and its text. A held signal logged at every step repeats its value
// row after row; copying its text costs a fraction of formatting it again, and the text of
// a double depends on its bits alone.
struct CsvWriter::LastNumber {
  std::uint64_t bits = 0x7ff8dead00000000;  // a NaN: never compared (NaNs are not formatted)
  std::size_t length = 0;
  char text[48];  // the shortest round trip of a double takes at most 24; double_to_chars
                  // uses the rest as scratch
};

// Shortest round trip, as std::to_chars writes it, into l.text; returns its length.
std::size_t CsvWriter::format(double v, LastNumber& l) {
  return static_cast<std::size_t>(double_to_chars(l.text, v) - l.text);
}

CsvWriter::CsvWriter(std::FILE* out) : out_(out), formatter_(&CsvWriter::format_loop, this) {
  filling_.reserve(kBatchNumbers);
}

CsvWriter::~CsvWriter() {
  flush();
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  formatter_.join();
}

void CsvWriter::columns(const std::vector<std::string>& names) {
  flush();  // the formatter is idle: the header goes straight to the file
  row_size_ = names.size() + 1;
  std::string header = "time";
  for (const std::string& name : names) header += "," + name;
  header += '\n';
  if (out_ != nullptr && std::fwrite(header.data(), 1, header.size(), out_) != header.size()) {
    const std::lock_guard lock(mutex_);
    ok_ = false;
  }
}

void CsvWriter::row(double time, std::span<const double> values) {
  filling_.push_back(time);
  filling_.insert(filling_.end(), values.begin(), values.end());
  ++rows_;
  if (filling_.size() >= kBatchNumbers) hand_off();
}

// When the formatter falls behind (formatting shortest round trips costs more than a small
// plant's step), the run's thread formats the oldest queued batch itself instead of
// waiting: both cores format, and the formatter thread writes the texts in order.
void CsvWriter::hand_off() {
  std::unique_lock lock(mutex_);
  while (pending_.size() >= kQueuedBatches) {
    if (ready_.size() >= kWaitingTexts) {
      idle_.wait(lock, [this] {
        return pending_.size() < kQueuedBatches || ready_.size() < kWaitingTexts;
      });
      continue;
    }
    Batch oldest = std::move(pending_.front());
    pending_.pop_front();
    lock.unlock();
    format_batch(oldest.numbers, caller_text_, caller_last_);
    lock.lock();
    ready_.push_back({oldest.sequence, std::move(caller_text_)});
    caller_text_ = spare_text();
    spare_.push_back(std::move(oldest.numbers));
    ++formatted_by_caller_;
    wake_.notify_one();  // it may be the next to write
  }
  pending_.push_back({handed_off_++, std::move(filling_)});
  if (spare_.empty()) {
    filling_ = {};
  } else {
    filling_ = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  wake_.notify_one();
  filling_.clear();
  filling_.reserve(kBatchNumbers);
}

bool CsvWriter::flush() {
  if (!filling_.empty()) hand_off();
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return pending_.empty() && ready_.empty() && !busy_; });
  if (out_ != nullptr && std::fflush(out_) != 0) ok_ = false;
  return ok_;
}

std::vector<char> CsvWriter::spare_text() {
  if (spare_texts_.empty()) return {};
  std::vector<char> text = std::move(spare_texts_.back());
  spare_texts_.pop_back();
  return text;
}

std::vector<CsvWriter::Formatted>::iterator CsvWriter::next_to_write() {
  return std::find_if(ready_.begin(), ready_.end(),
                      [this](const Formatted& f) { return f.sequence == next_written_; });
}

void CsvWriter::format_loop() {
  std::vector<char> text;
  std::vector<LastNumber> last;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock,
               [&] { return !pending_.empty() || next_to_write() != ready_.end() || stopping_; });
    if (pending_.empty() && next_to_write() == ready_.end()) return;  // stopping, all written
    busy_ = true;  // flush() waits for what follows to finish
    if (!pending_.empty()) {
      Batch batch = std::move(pending_.front());
      pending_.pop_front();
      lock.unlock();
      idle_.notify_all();  // room for the next batch
      format_batch(batch.numbers, text, last);
      lock.lock();
      ready_.push_back({batch.sequence, std::move(text)});
      text = spare_text();
      spare_.push_back(std::move(batch.numbers));
    }
    write_ready(lock);
    busy_ = false;
    idle_.notify_all();
  }
}

void CsvWriter::write_ready(std::unique_lock<std::mutex>& lock) {
  for (auto next = next_to_write(); next != ready_.end(); next = next_to_write()) {
    std::vector<char> text = std::move(next->text);
    ready_.erase(next);
    lock.unlock();
    const bool written =
        out_ == nullptr || std::fwrite(text.data(), 1, text.size(), out_) == text.size();
    lock.lock();
    if (!written) ok_ = false;
    ++next_written_;
    spare_texts_.push_back(std::move(text));
  }
}

void CsvWriter::format_batch(const std::vector<double>& numbers, std::vector<char>& text,
                             std::vector<LastNumber>& last) const {
  // At most 24 characters a number (shortest round trip) and its separator.
  text.resize(numbers.size() * 25);
  char* end = text.data();
  // A local copy: the stores through `end` may alias any member, which would reload it
  // from a cache line the run's thread writes at every row.
  const std::size_t row_size = row_size_;
  if (last.size() < row_size) last.resize(row_size);
  std::size_t column = 0;
  for (double v : numbers) {
    if (!std::isnan(v)) {
      LastNumber& l = last[column];
      const auto bits = std::bit_cast<std::uint64_t>(v);
      if (bits != l.bits) {
        l.length = format(v, l);
        l.bits = bits;
      }
      std::memcpy(end, l.text, l.length);
      end += l.length;
    }
    if (++column == row_size) {
      *end++ = '\n';
      column = 0;
    } else {
      *end++ = ',';
    }
  }
  text.resize(static_cast<std::size_t>(end - text.data()));
}

}  // namespace blockflow
