// The photometric calibration: a frame made with a known response, vignette and exposure is
// restored; bad calibrations are errors; and a rendered sequence seen through a strong vignette and
// a changing exposure tracks at least as well corrected as not.
#include "rendered_scene.hpp"

#include <fednav/core/error.hpp>
#include <fednav/eval/alignment.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/photometric_calibration.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

namespace fednav::vision {
namespace {

using ::testing::HasSubstr;

constexpr double kGamma = 2.2;

// G⁻¹(I) = 255 (I / 255)^γ, as pcalib.txt would list it (any scale: here × 4).
std::vector<double> gamma_inverse_response() {
  std::vector<double> g(256);
  for (int i = 0; i < 256; ++i) g[static_cast<std::size_t>(i)] = 4.0 * 255.0 * std::pow(i / 255.0, kGamma);
  return g;
}

// A strong radial fall-off: 1 at the centre, 0.35 in the corners.
std::vector<float> radial_vignette(int w, int h) {
  std::vector<float> v;
  const double r_max = std::hypot(w / 2.0, h / 2.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r = std::hypot(x - w / 2.0, y - h / 2.0) / r_max;
      v.push_back(static_cast<float>(1.0 - 0.65 * r * r));
    }
  return v;
}

// What the camera records of irradiance B (grey levels at the reference exposure): I = G(t/t_ref · V · B).
CameraFrame record(const std::vector<float>& irradiance, const std::vector<float>& vignette, int w, int h,
                   double exposure, double reference) {
  CameraFrame f;
  f.width = w;
  f.height = h;
  f.exposure = exposure;
  for (std::size_t i = 0; i < irradiance.size(); ++i) {
    const double e = std::min(255.0, exposure / reference * vignette[i] * irradiance[i]);
    f.pixels.push_back(static_cast<std::uint8_t>(std::lround(255.0 * std::pow(e / 255.0, 1.0 / kGamma))));
  }
  return f;
}

double mean_abs_error(const CameraFrame& f, const std::vector<float>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) sum += std::abs(f.pixels[i] - truth[i]);
  return sum / static_cast<double>(truth.size());
}

TEST(PhotometricCalibration, RestoresAFrameOfKnownResponseVignetteAndExposure) {
  const int w = 160, h = 120;
  std::vector<float> B;  // a ramp with stripes, 30..150 grey levels
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) B.push_back(static_cast<float>(30 + 0.6 * x + ((x / 8 + y / 8) % 2 ? 25 : 0)));
  const std::vector<float> V = radial_vignette(w, h);
  PhotometricCalibration calib(gamma_inverse_response(), V, w, h);
  const CameraFrame first = record(B, V, w, h, 0.010, 0.010);
  const CameraFrame restored_first = calib.correct(first);
  EXPECT_DOUBLE_EQ(calib.reference_exposure(), 0.010);
  // The same scene at 1.6x the exposure: the recorded frame is much brighter, the restored one not.
  const CameraFrame brighter = record(B, V, w, h, 0.016, 0.010);
  const CameraFrame restored = calib.correct(brighter);
  EXPECT_GT(mean_abs_error(brighter, B), 20.0);
  EXPECT_LT(mean_abs_error(restored_first, B), 1.5);
  EXPECT_LT(mean_abs_error(restored, B), 1.5);
  EXPECT_EQ(restored.time, brighter.time);
  EXPECT_EQ(restored.exposure, brighter.exposure);
  // Without the vignette part the corners stay dark: the correction is what restores them.
  PhotometricCalibration response_only(gamma_inverse_response(), {}, 0, 0);
  EXPECT_GT(mean_abs_error(response_only.correct(first), B), 10.0);
}

TEST(PhotometricCalibration, BadCalibrationsAndFramesThatDoNotFitAreErrors) {
  std::vector<double> g = gamma_inverse_response();
  EXPECT_THAT([&] { PhotometricCalibration(std::vector<double>(g.begin(), g.end() - 1), {}, 0, 0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("255 values, expected 256")));
  g[100] = g[98];
  EXPECT_THAT([&] { PhotometricCalibration(g, {}, 0, 0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not monotonic (value 100")));
  EXPECT_THAT([&] { PhotometricCalibration({}, std::vector<float>(50, 1.0f), 8, 8); },
              ::testing::ThrowsMessage<Error>(HasSubstr("expected 8x8")));
  EXPECT_THAT([&] { PhotometricCalibration({}, std::vector<float>(64, 0.0f), 8, 8); },
              ::testing::ThrowsMessage<Error>(HasSubstr("black")));
  PhotometricCalibration calib({}, radial_vignette(8, 8), 8, 8);
  CameraFrame f{0.0, 16, 8, std::vector<std::uint8_t>(128, 100), 0.01};
  ASSERT_TRUE(calib.mismatch(f).has_value());
  EXPECT_THAT(*calib.mismatch(f), HasSubstr("the vignette is 8x8, the frame 16x8"));
  EXPECT_THROW((void)calib.correct(f), Error);
  f = CameraFrame{0.0, 8, 8, std::vector<std::uint8_t>(64, 100), std::nan("")};
  EXPECT_THAT(calib.mismatch(f).value_or(""), HasSubstr("exposure"));
  f.exposure = 0.0;  // not given: no exposure correction, the vignette still applies
  EXPECT_FALSE(calib.mismatch(f).has_value());
  EXPECT_EQ(calib.correct(f).pixels[0], 255);  // the darkest corner, 100 / 0.35 saturates
}

// ATE (Sim(3)-aligned) over the tracked frames, and how many were tracked.
struct Tracked {
  int frames = 0;
  double ate = 0.0;
};

Tracked track_all(const std::vector<CameraFrame>& frames, const test::RenderedSequence& seq) {
  auto vo = make_direct_odometry(seq.camera);
  std::vector<Eigen::Vector3d> est, ref;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FrameResult r = vo->track(frames[i]);
    EXPECT_TRUE(r.T_world_cam.translation().allFinite());
    if (!r.tracking_ok()) continue;
    est.push_back(r.T_world_cam.translation());
    ref.push_back(seq.T_world_cam[i].translation());
  }
  Tracked t;
  t.frames = static_cast<int>(est.size());
  if (est.size() < 3) return t;
  const eval::AlignmentResult a = eval::umeyama(est, ref, true);
  double sq = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k)
    sq += (a.scale * (a.T_ref_est.linear() * est[k]) + a.T_ref_est.translation() - ref[k]).squaredNorm();
  t.ate = std::sqrt(sq / static_cast<double>(est.size()));
  return t;
}

TEST(PhotometricCalibration, CorrectedSequenceTracksAtLeastAsWell) {
  const test::RenderedSequence& seq = test::moving_sequence();
  const int w = seq.camera.width, h = seq.camera.height;
  const std::vector<float> V = radial_vignette(w, h);
  PhotometricCalibration calib(gamma_inverse_response(), V, w, h);
  std::vector<CameraFrame> recorded, corrected;
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    // The renderer's frame as irradiance; the exposure swings between 0.6x and 1.5x, the auto
    // exposure of a camera walking past lights.
    const CameraFrame& f = seq.frames[i];
    const std::vector<float> B(f.pixels.begin(), f.pixels.end());
    const double t = 0.010 * (1.05 + 0.45 * std::sin(0.5 * static_cast<double>(i)));
    CameraFrame r = record(B, V, w, h, t, 0.010);
    r.time = f.time;
    recorded.push_back(r);
    corrected.push_back(calib.correct(r));
  }
  const Tracked raw = track_all(recorded, seq);
  const Tracked fixed = track_all(corrected, seq);
  ASSERT_GT(fixed.frames, 30) << "the corrected sequence should track";
  EXPECT_GE(fixed.frames, raw.frames - 2) << "within a frame or two of the raw sequence's count";
  EXPECT_LE(fixed.ate, std::max(raw.ate, 0.02)) << "raw: " << raw.frames << " frames, ATE " << raw.ate
                                                << " m; corrected: " << fixed.frames << " frames, ATE " << fixed.ate;
  std::cout << "[          ] raw " << raw.frames << " frames ATE " << raw.ate << " m; corrected " << fixed.frames
            << " frames ATE " << fixed.ate << " m\n";
}

}  // namespace
}  // namespace fednav::vision
