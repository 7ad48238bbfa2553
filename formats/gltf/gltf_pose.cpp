#include "gltf_pose.h"

#include "gltf_accessor.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace octex::gltf_detail {

namespace {

enum class Interp { Linear, Step, CubicSpline };
enum class Path { Translation, Rotation, Scale, Weights, Other };

/// One channel's keys, validated.
struct Track {
    std::vector<double> times;
    Values values;  // one per key, or in-tangent, value, out-tangent per key (CUBICSPLINE)
    Interp interp = Interp::Linear;
    Path path = Path::Other;
    int node = -1;
};

Path pathOf(const std::string& p) {
    if (p == "translation") return Path::Translation;
    if (p == "rotation") return Path::Rotation;
    if (p == "scale") return Path::Scale;
    if (p == "weights") return Path::Weights;
    return Path::Other;
}

Trs restTrs(const tinygltf::Node& node) {
    Trs trs;
    if (node.translation.size() == 3)
        std::copy(node.translation.begin(), node.translation.end(), trs.translation.begin());
    if (node.rotation.size() == 4) std::copy(node.rotation.begin(), node.rotation.end(), trs.rotation.begin());
    if (node.scale.size() == 3) std::copy(node.scale.begin(), node.scale.end(), trs.scale.begin());
    return trs;
}

Result<Track> readTrack(const tinygltf::Model& model, const tinygltf::Animation& anim,
                        const tinygltf::AnimationChannel& ch, const std::string& what) {
    Track tr;
    tr.path = pathOf(ch.target_path);
    if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= anim.samplers.size())
        return invalidData(what + ": sampler " + std::to_string(ch.sampler) + " does not exist");
    const tinygltf::AnimationSampler& s = anim.samplers[static_cast<size_t>(ch.sampler)];
    if (s.interpolation.empty() || s.interpolation == "LINEAR")
        tr.interp = Interp::Linear;
    else if (s.interpolation == "STEP")
        tr.interp = Interp::Step;
    else if (s.interpolation == "CUBICSPLINE")
        tr.interp = Interp::CubicSpline;
    else
        return invalidData(what + ": unknown interpolation '" + s.interpolation + "'");
    if (tr.path != Path::Other) {
        if (ch.target_node < 0 || static_cast<size_t>(ch.target_node) >= model.nodes.size())
            return invalidData(what + ": target node " + std::to_string(ch.target_node) + " does not exist");
        tr.node = ch.target_node;
    }
    if (tr.path != Path::Other && tr.path != Path::Weights &&
        model.nodes[static_cast<size_t>(tr.node)].matrix.size() == 16)
        return invalidData(what + ": target node " + std::to_string(tr.node) +
                           " has a matrix, which cannot be animated");

    OCTEX_ASSIGN_OR_RETURN(Values in, readAccessor(model, s.input, what + ": input "));
    if (in.components != 1 || in.count == 0) return invalidData(what + ": input is not one or more scalar times");
    tr.times = std::move(in.data);
    for (size_t i = 0; i < tr.times.size(); ++i) {
        if (!std::isfinite(tr.times[i]))
            return invalidData(what + ": key time " + std::to_string(i) + " is not finite");
        if (i > 0 && !(tr.times[i] > tr.times[i - 1]))
            return invalidData(what + ": key times are not strictly increasing at key " + std::to_string(i));
    }
    if (tr.path == Path::Weights || tr.path == Path::Other) return tr;

    OCTEX_ASSIGN_OR_RETURN(Values out, readAccessor(model, s.output, what + ": output "));
    const int comps = tr.path == Path::Rotation ? 4 : 3;
    const size_t perKey = tr.interp == Interp::CubicSpline ? 3 : 1;
    if (out.components != comps || out.count != tr.times.size() * perKey)
        return invalidData(what + ": output is not " + std::to_string(perKey) + " " + (comps == 4 ? "VEC4" : "VEC3") +
                           " per key (" + std::to_string(tr.times.size()) + " keys, " + std::to_string(out.count) +
                           " values)");
    for (size_t i = 0; i < out.data.size(); ++i)
        if (!std::isfinite(out.data[i]))
            return invalidData(what + ": output value " + std::to_string(i / static_cast<size_t>(comps)) +
                               " is not finite");
    tr.values = std::move(out);
    return tr;
}

using Vec4 = std::array<double, 4>;

Vec4 valueAt(const Values& v, size_t i) {
    Vec4 r{{0, 0, 0, 0}};
    for (int c = 0; c < v.components; ++c) r[static_cast<size_t>(c)] = v.at(i, c);
    return r;
}

Vec4 normalised(Vec4 q) {
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (len > 0)
        for (double& e : q) e /= len;
    return q;
}

/// Shortest-arc spherical interpolation of two unit quaternions.
Vec4 slerp(Vec4 a, Vec4 b, double s) {
    a = normalised(a);
    b = normalised(b);
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    if (d < 0) {
        d = -d;
        for (double& e : b) e = -e;
    }
    double wa = 1 - s, wb = s;
    if (d < 1 - 1e-9) {
        const double theta = std::acos(std::min(d, 1.0));
        const double sinTheta = std::sin(theta);
        wa = std::sin((1 - s) * theta) / sinTheta;
        wb = std::sin(s * theta) / sinTheta;
    }
    Vec4 r{};
    for (size_t c = 0; c < 4; ++c) r[c] = wa * a[c] + wb * b[c];
    return normalised(r);
}

/// The track's value at time t (components as its path needs).
Vec4 evaluate(const Track& tr, double t) {
    const bool cubic = tr.interp == Interp::CubicSpline;
    const size_t keys = tr.times.size();
    auto key = [&](size_t k) { return valueAt(tr.values, cubic ? 3 * k + 1 : k); };
    Vec4 r{};
    if (keys == 1 || t <= tr.times.front()) {
        r = key(0);
    } else if (t >= tr.times.back()) {
        r = key(keys - 1);
    } else {
        const size_t k =
            static_cast<size_t>(std::upper_bound(tr.times.begin(), tr.times.end(), t) - tr.times.begin()) - 1;
        const double t0 = tr.times[k], dt = tr.times[k + 1] - t0;
        const double s = (t - t0) / dt;
        if (tr.interp == Interp::Step) {
            r = key(k);
        } else if (tr.interp == Interp::Linear) {
            if (tr.path == Path::Rotation) return slerp(key(k), key(k + 1), s);
            const Vec4 a = key(k), b = key(k + 1);
            for (size_t c = 0; c < 4; ++c) r[c] = a[c] + s * (b[c] - a[c]);
        } else {
            // Hermite spline (glTF 2.0 Appendix C): v_k, its out-tangent b_k, v_k+1 and its in-tangent a_k+1.
            const Vec4 v0 = key(k), b0 = valueAt(tr.values, 3 * k + 2);
            const Vec4 v1 = key(k + 1), a1 = valueAt(tr.values, 3 * (k + 1));
            const double s2 = s * s, s3 = s2 * s;
            const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
            for (size_t c = 0; c < 4; ++c) r[c] = h00 * v0[c] + h10 * dt * b0[c] + h01 * v1[c] + h11 * dt * a1[c];
        }
    }
    return tr.path == Path::Rotation ? normalised(r) : r;
}

}  // namespace

Mat4 restLocalMatrix(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
        Mat4 m{};
        std::copy(node.matrix.begin(), node.matrix.end(), m.begin());
        return m;
    }
    return trsMatrix(restTrs(node));
}

Result<AnimatedLocals> animatedLocalMatrices(const tinygltf::Model& model, double seconds) {
    if (!std::isfinite(seconds)) return invalidArgument("the pose time is not finite");
    std::vector<Track> tracks;
    AnimatedLocals out;
    for (size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& anim = model.animations[a];
        const std::string aname =
            "animation " + std::to_string(a) + (anim.name.empty() ? std::string() : " '" + anim.name + "'");
        for (size_t c = 0; c < anim.channels.size(); ++c) {
            OCTEX_ASSIGN_OR_RETURN(Track tr,
                                   readTrack(model, anim, anim.channels[c], aname + " channel " + std::to_string(c)));
            out.animationSeconds = std::max(out.animationSeconds, tr.times.back());
            if (tr.path != Path::Weights && tr.path != Path::Other) tracks.push_back(std::move(tr));
        }
    }
    out.clamped = seconds < 0 || seconds > out.animationSeconds;
    out.seconds = std::clamp(seconds, 0.0, out.animationSeconds);

    std::vector<Trs> trs(model.nodes.size());
    std::vector<char> animated(model.nodes.size(), 0);
    for (size_t i = 0; i < model.nodes.size(); ++i) trs[i] = restTrs(model.nodes[i]);
    for (const Track& tr : tracks) {
        const Vec4 v = evaluate(tr, out.seconds);
        Trs& t = trs[static_cast<size_t>(tr.node)];
        if (tr.path == Path::Translation) std::copy(v.begin(), v.begin() + 3, t.translation.begin());
        if (tr.path == Path::Scale) std::copy(v.begin(), v.begin() + 3, t.scale.begin());
        if (tr.path == Path::Rotation) t.rotation = v;
        animated[static_cast<size_t>(tr.node)] = 1;
    }
    out.local.resize(model.nodes.size());
    for (size_t i = 0; i < model.nodes.size(); ++i)
        out.local[i] = animated[i] ? trsMatrix(trs[i]) : restLocalMatrix(model.nodes[i]);
    return out;
}

}  // namespace octex::gltf_detail
