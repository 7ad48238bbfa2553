// NearestDescent: the leaf holding the point, down the kept path of nodes.
#include "nearest_descent.h"

#include <algorithm>
#include <string>

namespace octex::lookup {

Status NearestDescent::lookup(SamplerState& s, float* out) {
    if (m_path.empty()) m_path.resize(size_t(s.depth) + 1);
    int d;
    if (m_top < 0) {
        m_path[0] = {&s.session->top(), 0};
        d = 0;
    } else {
        d = std::min(s.sharedDepth(m_q), m_top);
    }
    m_top = -1;
    m_q = s.q;
    for (;; ++d) {
        if (d >= s.depth) return invalidData("a node at the maximum depth " + std::to_string(s.depth));
        const PathNode& at = m_path[size_t(d)];
        const NodeHeader& h = at.block->nodes[at.node];
        const int c = s.childBits(d);
        if (!(h.childMask >> c & 1u)) {
            s.noColour(out);
            break;
        }
        if (h.leafMask >> c & 1u) {
            s.decoder.decode(at.block->leaf(at.node, c), out);
            break;
        }
        if (!s.interiorChild(at.block, at.node, c, d, m_path[size_t(d) + 1])) return s.failure;
    }
    m_top = d;
    return Status::ok();
}

}  // namespace octex::lookup
