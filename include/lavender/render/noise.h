// Sensor noise applied to a rendered frame, on the CPU, drawn from a
// generator seeded by the frame seed (never the clock), so a noisy frame is
// as reproducible as a clean one.
// Threading: reentrant; each call makes its own generators.
#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "lavender/render/camera.h"

namespace lavender::render {

// Gaussian error with sigma(z) = sigma_at_1m_m * z^2, then holes; readings
// pushed outside [depth_min_m, depth_max_m] become 0. No-op when both are 0.
void add_depth_noise(cv::Mat& depth_m, const CameraParams& camera, std::uint64_t frame_seed);

// Per-channel Gaussian noise of camera.rgb_noise levels; no-op when 0.
void add_rgb_noise(cv::Mat& rgb, const CameraParams& camera, std::uint64_t frame_seed);

// A camera's white balance (or exposure) error on an encoded CV_8UC3 frame:
// each channel decoded from sRGB to linear, multiplied by its gain, clipped
// and encoded again, as a gain before the sensor's encoding would be.
// Throws std::invalid_argument for a gain that is not finite and positive.
void apply_channel_gains(cv::Mat& rgb, const std::array<double, 3>& gains);

}  // namespace lavender::render
