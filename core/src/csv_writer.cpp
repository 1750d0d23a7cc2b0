#include "blockflow/csv_writer.h"

#include <charconv>
#include <cstring>

namespace blockflow {

namespace {
constexpr std::size_t kFlushAt = 1 << 16;
}

CsvWriter::CsvWriter(std::FILE* out) : out_(out), buffer_(kFlushAt + 4096) {}

CsvWriter::~CsvWriter() {
  flush();
}

void CsvWriter::reserve(std::size_t n) {
  if (used_ + n > buffer_.size()) {
    flush();
    if (n > buffer_.size()) buffer_.resize(n);
  }
}

void CsvWriter::write_header(const std::vector<std::string>& columns) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    reserve(columns[i].size() + 1);
    if (i > 0) buffer_[used_++] = ',';
    std::memcpy(buffer_.data() + used_, columns[i].data(), columns[i].size());
    used_ += columns[i].size();
  }
  reserve(1);
  buffer_[used_++] = '\n';
}

void CsvWriter::put_number(double v) {
  // Shortest text that reads back as the same double.
  auto [end, ec] = std::to_chars(buffer_.data() + used_, buffer_.data() + buffer_.size(), v);
  used_ = static_cast<std::size_t>(end - buffer_.data());
}

void CsvWriter::begin_row(double time) {
  reserve(32);
  put_number(time);
}

void CsvWriter::value(double v) {
  reserve(33);
  buffer_[used_++] = ',';
  put_number(v);
}

void CsvWriter::empty() {
  reserve(1);
  buffer_[used_++] = ',';
}

void CsvWriter::end_row() {
  reserve(1);
  buffer_[used_++] = '\n';
  ++rows_;
  if (used_ >= kFlushAt) flush();
}

bool CsvWriter::flush() {
  if (used_ > 0 && out_ != nullptr) {
    if (std::fwrite(buffer_.data(), 1, used_, out_) != used_) ok_ = false;
  }
  used_ = 0;
  if (out_ != nullptr && std::fflush(out_) != 0) ok_ = false;
  return ok_;
}

}  // namespace blockflow
