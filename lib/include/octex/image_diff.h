// Comparing two images or two sets of colour samples: the numbers oct-diff
// reports and CI gates on (DESIGN.md §12).
//
// Pure arithmetic over float RGBA: reading the files is formats/' job
// (readImageForDiff in octex/image_io.h). Values are compared as given; for
// oct-diff they are the images' encoded values scaled to [0,1] (an 8-bit code
// over 255), so an error of 1/255 is one 8-bit code value.
#pragma once

#include <cstdint>
#include <vector>

#include "octex/status.h"

namespace octex {

/// An RGBA float image, rows top to bottom, 4 interleaved values per pixel.
struct RgbaImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  ///< width * height * 4 values
};

/// The default per-channel error over which a pixel counts as "over the
/// threshold": half an 8-bit code value, so any pixel whose 8-bit encodings
/// differ counts, and float noise below the quantisation step does not.
inline constexpr double kDefaultDiffThreshold = 0.5 / 255.0;

/// What a comparison found. Errors are over the R, G and B channels of the
/// compared pixels (or points); alpha only decides which are compared.
struct ImageDiff {
    uint64_t total = 0;     ///< pixels (or points) offered
    uint64_t compared = 0;  ///< those the errors are over
    uint64_t excluded = 0;  ///< total - compared: covered by neither (or, for samples, uncoloured in either)
    double rmse = 0.0;      ///< sqrt(mean over compared pixels and their 3 channels of squared error); 0 when none
    double psnr = 0.0;      ///< 20 log10(1 / rmse); +infinity when rmse is 0
    double maxError = 0.0;  ///< the largest absolute channel error
    double threshold = kDefaultDiffThreshold;  ///< the threshold the counts below use
    uint64_t overThreshold = 0;                ///< compared pixels whose largest channel error exceeds `threshold`
    double overThresholdShare = 0.0;           ///< overThreshold / compared (0 when none compared)
};

/// Compares `a` and `b` pixel by pixel over the pixels either covers (alpha > 0
/// in a or in b); pixels neither covers are counted in `excluded`. Colours are
/// compared as stored (premultiplied or straight, whatever the images hold);
/// a NaN channel counts as an infinite error.
///  - InvalidArgument: the sizes differ, or an image's rgba vector does not hold
///    width * height * 4 values, or `threshold` is negative or NaN.
Result<ImageDiff> diffImages(const RgbaImage& a, const RgbaImage& b, double threshold = kDefaultDiffThreshold);

/// Accumulates the same statistics over paired colour samples (two textures'
/// look-ups at the same points): add() each pair or exclude() a point where
/// either side has no colour, then result(). Deterministic for a given order of
/// calls; sums are kept in double.
class DiffAccumulator {
public:
    /// Precondition: threshold >= 0 (diffImages checks it; callers of this class must).
    explicit DiffAccumulator(double threshold = kDefaultDiffThreshold) : m_threshold(threshold) {}

    /// One compared pixel or point: the R, G, B values of each side.
    void add(const float* rgbA, const float* rgbB);
    /// One pixel or point that is not compared.
    void exclude() { ++m_excluded; }

    ImageDiff result() const;

private:
    double m_threshold;
    double m_sumSquares = 0.0;
    double m_maxError = 0.0;
    uint64_t m_compared = 0;
    uint64_t m_excluded = 0;
    uint64_t m_over = 0;
};

}  // namespace octex
