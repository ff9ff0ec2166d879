#pragma once
/// @file
/// A dataset's time series of samples (IMU, magnetometer, ground truth): held in memory, or read
/// forward from its file each time it is walked, so that an hour of 200 Hz data streams through
/// `fednav run` in the memory of a few samples (docs/io.md, "Memory against the recording's length").

#include <fednav/core/time.hpp>

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace fednav::io {

/// One forward pass over a series.
template <class T>
class SampleReader {
 public:
  virtual ~SampleReader() = default;
  /// The next sample in time order, or nothing at the end. Throws what the series' parser throws
  /// (FileError, ParseError naming the file and line).
  [[nodiscard]] virtual std::optional<T> next() = 0;
};

/// A time-ordered series of samples (each with a `time` member). Copies share the samples.
template <class T>
class SampleSeries {
 public:
  /// Opens a new forward pass over a file-backed series.
  using ReaderFactory = std::function<std::unique_ptr<SampleReader<T>>()>;

  /// An empty series.
  SampleSeries() : state_(std::make_shared<State>()) { state_->loaded = true; }

  /// Samples held in memory, in time order.
  explicit SampleSeries(std::vector<T> samples) : SampleSeries() {
    state_->samples = std::move(samples);
    if (!state_->samples.empty()) {
      state_->count = state_->samples.size();
      state_->first = state_->samples.front().time;
      state_->last = state_->samples.back().time;
    }
  }

  /// Samples read from a file through `open_reader`. One pass is made here, which checks every line
  /// (the parser's errors are thrown from here) and counts the samples; nothing is kept but the
  /// count and the time span.
  [[nodiscard]] static SampleSeries from_reader(ReaderFactory open_reader) {
    std::size_t count = 0;
    Time first = 0.0, last = 0.0;
    const std::unique_ptr<SampleReader<T>> reader = open_reader();
    while (std::optional<T> sample = reader->next()) {
      if (count++ == 0) first = sample->time;
      last = sample->time;
    }
    return SampleSeries(std::move(open_reader), count, first, last);
  }

  /// Samples read through `open_reader` from a file whose samples were checked and counted already
  /// (a bag's topic, by the pass at open): `count` samples from `first` to `last`.
  SampleSeries(ReaderFactory open_reader, std::size_t count, Time first, Time last) : SampleSeries() {
    State& s = *state_;
    s.open = std::move(open_reader);
    s.loaded = false;
    s.count = count;
    s.first = first;
    s.last = last;
  }

  [[nodiscard]] std::size_t size() const { return state_->count; }
  [[nodiscard]] bool empty() const { return state_->count == 0; }
  /// Time of the first and last sample (0 for an empty series).
  [[nodiscard]] Time first_time() const { return state_->first; }
  [[nodiscard]] Time last_time() const { return state_->last; }

  /// A new forward pass from the first sample: from memory when the samples are held, else from the file.
  [[nodiscard]] std::unique_ptr<SampleReader<T>> reader() const {
    {
      const std::lock_guard lock(state_->mutex);
      if (!state_->loaded) return state_->open();
    }
    return std::make_unique<HeldReader>(state_);
  }

  /// The first sample, if any (reads only that one from a file).
  [[nodiscard]] std::optional<T> first() const { return empty() ? std::nullopt : reader()->next(); }

  /// The whole series in memory: a file-backed series is read on the first call and then held for
  /// the life of the series (and its copies). For tools and tests; a long run walks reader().
  [[nodiscard]] const std::vector<T>& all() const {
    const std::lock_guard lock(state_->mutex);
    if (!state_->loaded) {
      std::unique_ptr<SampleReader<T>> reader = state_->open();
      state_->samples.clear();  // a pass that threw before left part of the series
      state_->samples.reserve(state_->count);
      while (std::optional<T> sample = reader->next()) state_->samples.push_back(std::move(*sample));
      state_->loaded = true;
    }
    return state_->samples;
  }

 private:
  struct State {
    std::mutex mutex;  // guards loaded and samples: all() may fill them from any copy
    bool loaded = false;
    std::vector<T> samples;
    ReaderFactory open;
    std::size_t count = 0;
    Time first = 0.0, last = 0.0;
  };

  // A pass over the held samples; keeps them alive.
  class HeldReader final : public SampleReader<T> {
   public:
    explicit HeldReader(std::shared_ptr<const State> state) : state_(std::move(state)) {}
    std::optional<T> next() override {
      if (i_ >= state_->samples.size()) return std::nullopt;
      return state_->samples[i_++];
    }

   private:
    std::shared_ptr<const State> state_;
    std::size_t i_ = 0;
  };

  std::shared_ptr<State> state_;
};

/// Every sample of `series` from `start` to `end` (inclusive), read from the front.
template <class T>
[[nodiscard]] std::vector<T> samples_between(const SampleSeries<T>& series, Time start, Time end) {
  std::vector<T> out;
  const std::unique_ptr<SampleReader<T>> reader = series.reader();
  while (std::optional<T> sample = reader->next()) {
    if (sample->time > end) break;
    if (sample->time >= start) out.push_back(std::move(*sample));
  }
  return out;
}

}  // namespace fednav::io
