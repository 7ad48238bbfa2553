// Node transforms of a glTF model: at rest, and with its animations evaluated
// at a time (glTF 2.0 §3.11). Private to formats/gltf.
#pragma once

#include <vector>

#include "gltf_transform.h"
#include "octex/status.h"

namespace tinygltf {
class Model;
class Node;
}  // namespace tinygltf

namespace octex::gltf_detail {

/// A node's own transform: its matrix when it has one, else T * R * S.
Mat4 restLocalMatrix(const tinygltf::Node& node);

/// Every node's local matrix with the animations applied at one time.
struct AnimatedLocals {
    std::vector<Mat4> local;        ///< one per node of the model
    double animationSeconds = 0.0;  ///< the latest keyframe time of every animation (0 when none)
    double seconds = 0.0;           ///< the time evaluated: the request clamped to [0, animationSeconds]
    bool clamped = false;           ///< the request was outside [0, animationSeconds]
};

/// Evaluates every channel of every animation, in file order (a later channel
/// on the same node and path wins), at `seconds` clamped to [0, animationSeconds];
/// each sampler holds its first / last value before / after its own keys.
/// translation and scale are interpolated per component, rotation by
/// shortest-arc slerp (LINEAR) or normalised after the spline (CUBICSPLINE);
/// STEP holds the key at or before the time. Morph target "weights" channels
/// are validated for their times only and otherwise ignored (no morphing);
/// channels with other paths (extensions) are ignored.
///
/// InvalidData, one line naming "animation N 'name' channel C": a sampler or
/// target node that does not exist, a target node with a matrix (glTF forbids
/// animating it), an unknown interpolation, key times that are not finite
/// scalars or not strictly increasing, an output that is not VEC3 (translation,
/// scale) / VEC4 (rotation) or does not hold one value per key (three for
/// CUBICSPLINE), a value that is not finite. `seconds` must be finite.
Result<AnimatedLocals> animatedLocalMatrices(const tinygltf::Model& model, double seconds);

}  // namespace octex::gltf_detail
