// Bilinear sampling with glTF wrap modes.
#include "octex/texture_map.h"

#include <algorithm>
#include <cmath>

namespace octex {

namespace {
int wrapIndex(int64_t i, int n, WrapMode mode) {
    switch (mode) {
        case WrapMode::Repeat: return int(((i % n) + n) % n);
        case WrapMode::MirroredRepeat: {
            const int64_t m = ((i % (2 * n)) + 2 * n) % (2 * n);
            return int(m < n ? m : 2 * n - 1 - m);
        }
        case WrapMode::ClampToEdge: break;
    }
    return int(std::clamp<int64_t>(i, 0, n - 1));
}
}  // namespace

void TextureMap::sampleBilinear(double u, double v, WrapMode wrapS, WrapMode wrapT, float* rgba) const {
    const double x = u * width - 0.5, y = v * height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const float tx = float(x - fx), ty = float(y - fy);
    // Reduce far-off UVs first so the integer conversion cannot overflow (the wrap is periodic).
    const auto base = [](double f, int n, WrapMode mode) {
        const double period = mode == WrapMode::MirroredRepeat ? 2.0 * n : double(n);
        return mode == WrapMode::ClampToEdge ? int64_t(std::clamp(f, -1.0, double(n)))
                                             : int64_t(f - period * std::floor(f / period));
    };
    // Both texels inside the map: every wrap mode leaves them as they are.
    const auto pair = [&](double f, int n, WrapMode mode, int& lo, int& hi) {
        if (f >= 0.0 && f < double(n - 1)) {
            lo = int(f);
            hi = lo + 1;
            return;
        }
        const int64_t i = base(f, n, mode);
        lo = wrapIndex(i, n, mode);
        hi = wrapIndex(i + 1, n, mode);
    };
    int xa, xb, ya, yb;
    pair(fx, width, wrapS, xa, xb);
    pair(fy, height, wrapT, ya, yb);
    const float *a = texel(xa, ya), *b = texel(xb, ya), *c = texel(xa, yb), *d = texel(xb, yb);
    for (int k = 0; k < 4; ++k) {
        const float top = a[k] + (b[k] - a[k]) * tx, bottom = c[k] + (d[k] - c[k]) * tx;
        rgba[k] = top + (bottom - top) * ty;
    }
}

}  // namespace octex
