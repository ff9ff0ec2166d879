#include "pipeline/measurement_buffer.hpp"

#include <algorithm>

namespace fednav::pipeline {

void MeasurementBuffer::push(Time key, BufferedMeasurement measurement) {
  newest_ = std::max(newest_.value_or(key), key);
  queue_.emplace(Key{key, sequence_++}, std::move(measurement));
}

std::optional<Buffered> MeasurementBuffer::pop(bool flush) {
  if (queue_.empty()) return std::nullopt;
  if (!flush && queue_.begin()->first.first > *newest_ - latency_) return std::nullopt;
  auto node = queue_.extract(queue_.begin());
  Buffered next{node.key().first, node.key().second, std::move(node.mapped())};
  released_ = std::max(released_.value_or(next.key), next.key);
  return next;
}

}  // namespace fednav::pipeline
