#include "pipeline/measurement_buffer.hpp"

#include <algorithm>

namespace fednav::pipeline {

MeasurementBuffer::MeasurementBuffer(double latency, std::vector<bool> expected)
    : latency_(latency), expected_(std::move(expected)), last_(expected_.size()) {}

void MeasurementBuffer::push(Time key, BufferedMeasurement measurement, std::size_t stream,
                             std::optional<Time> passed) {
  newest_ = std::max(newest_.value_or(key), key);
  const Time mark = std::max(key, passed.value_or(key));
  if (stream < last_.size()) last_[stream] = std::max(last_[stream].value_or(mark), mark);
  queue_.emplace(Key{key, sequence_++}, std::move(measurement));
}

std::optional<Time> MeasurementBuffer::watermark() const {
  std::optional<Time> mark;
  for (std::size_t s = 0; s < expected_.size(); ++s) {
    if (!expected_[s]) continue;
    if (!last_[s]) return std::nullopt;
    mark = std::min(mark.value_or(*last_[s]), *last_[s]);
  }
  return mark;
}

std::optional<Buffered> MeasurementBuffer::pop(bool flush) {
  if (queue_.empty()) return std::nullopt;
  const Time front = queue_.begin()->first.first;
  const std::optional<Time> mark = watermark();
  const bool due = flush || front <= *newest_ - latency_ || (mark && front <= *mark);
  if (!due) return std::nullopt;
  auto node = queue_.extract(queue_.begin());
  Buffered next{node.key().first, node.key().second, std::move(node.mapped())};
  released_ = std::max(released_.value_or(next.key), next.key);
  return next;
}

}  // namespace fednav::pipeline
