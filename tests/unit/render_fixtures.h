// What renderer tests share: a camera looking down at the plane z = 0, and a
// shader of one colour.
#pragma once

#include <memory>

#include "octex/render.h"

namespace octex::test_support {

/// Looking down −z at the square [-1, 1]² of the plane z = 0, orthographic, size × size pixels.
inline Camera orthoFront(int size) {
    Camera c;
    c.position = {0, 0, 5};
    c.target = {0, 0, 0};
    c.up = {0, 1, 0};
    c.width = c.height = size;
    c.orthoHeight = 2.0;
    return c;
}

/// Shades every hit grey `value` (R = G = B).
class ConstantShader final : public SurfaceShader {
    struct Context final : ShadingContext {
        explicit Context(float v) : value(v) {}
        Result<bool> shade(const SurfaceHit&, float* rgb) override {
            rgb[0] = rgb[1] = rgb[2] = value;
            return true;
        }
        float value;
    };

public:
    explicit ConstantShader(float value) : m_value(value) {}
    std::unique_ptr<ShadingContext> newContext() const override { return std::make_unique<Context>(m_value); }

private:
    float m_value;
};

}  // namespace octex::test_support
