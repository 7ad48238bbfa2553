// Image and sample comparison statistics (octex/image_diff.h).
#include "octex/image_diff.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace octex {

void DiffAccumulator::add(const float* rgbA, const float* rgbB) {
    double largest = 0.0;
    for (int c = 0; c < 3; ++c) {
        double e = std::fabs(double(rgbA[c]) - double(rgbB[c]));
        if (std::isnan(e)) e = std::numeric_limits<double>::infinity();
        m_sumSquares += e * e;
        largest = std::max(largest, e);
    }
    m_maxError = std::max(m_maxError, largest);
    if (largest > m_threshold) ++m_over;
    ++m_compared;
}

ImageDiff DiffAccumulator::result() const {
    ImageDiff d;
    d.compared = m_compared;
    d.excluded = m_excluded;
    d.total = m_compared + m_excluded;
    d.threshold = m_threshold;
    d.maxError = m_maxError;
    d.overThreshold = m_over;
    if (m_compared > 0) {
        d.rmse = std::sqrt(m_sumSquares / (3.0 * double(m_compared)));
        d.overThresholdShare = double(m_over) / double(m_compared);
    }
    d.psnr = d.rmse > 0.0 ? 20.0 * std::log10(1.0 / d.rmse) : std::numeric_limits<double>::infinity();
    return d;
}

Result<ImageDiff> diffImages(const RgbaImage& a, const RgbaImage& b, double threshold) {
    if (!(threshold >= 0.0)) return invalidArgument("threshold " + std::to_string(threshold) + " is not >= 0");
    for (const RgbaImage* image : {&a, &b}) {
        const uint64_t expected = uint64_t(std::max(image->width, 0)) * uint64_t(std::max(image->height, 0)) * 4;
        if (image->width <= 0 || image->height <= 0 || image->rgba.size() != expected)
            return invalidArgument("image " + std::string(image == &a ? "A" : "B") + " of " +
                                   std::to_string(image->width) + "x" + std::to_string(image->height) + " holds " +
                                   std::to_string(image->rgba.size()) + " values, not width*height*4");
    }
    if (a.width != b.width || a.height != b.height)
        return invalidArgument("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                               " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
    DiffAccumulator acc(threshold);
    const size_t pixels = size_t(a.width) * size_t(a.height);
    for (size_t p = 0; p < pixels; ++p) {
        const float* pa = &a.rgba[p * 4];
        const float* pb = &b.rgba[p * 4];
        if (pa[3] > 0.0f || pb[3] > 0.0f)
            acc.add(pa, pb);
        else
            acc.exclude();
    }
    return acc.result();
}

}  // namespace octex
