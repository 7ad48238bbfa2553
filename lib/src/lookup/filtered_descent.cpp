// FilteredDescent: the first node valid for minification at or below a level, down the kept path.
#include "filtered_descent.h"

#include <algorithm>
#include <string>

namespace octex::lookup {

Status FilteredDescent::levelValue(SamplerState& s, int level, float* out, bool* usePoint) {
    if (m_path.empty()) m_path.resize(size_t(s.depth) + 1);
    // Nodes above `level` only lead the way, so the kept path serves down to
    // the deepest depth this point shares with the last one.
    int d;
    if (m_top < 0 || s.q != m_q) {
        const int shared = m_top < 0 ? 0 : std::min(s.sharedDepth(m_q), m_top);
        if (m_top < 0) m_path[0] = {&s.session->top(), 0};
        m_top = shared;
        m_q = s.q;
    }
    d = std::min(level, m_top);
    *usePoint = false;
    for (;; ++d) {
        const PathNode& at = m_path[size_t(d)];
        const NodeBlock& block = *at.block;
        const NodeHeader& h = block.nodes[at.node];
        if (d >= level && h.hasMip()) {
            s.decoder.decode(block.mipValues + size_t(at.node) * block.bytesPerValue, out);
            return Status::ok();
        }
        if (d >= s.depth) return invalidData("a node at the maximum depth " + std::to_string(s.depth));
        const int c = s.childBits(d);
        if (!(h.childMask >> c & 1u)) {  // an empty cell: nothing of the point's own to average
            *usePoint = true;
            return Status::ok();
        }
        if (h.leafMask >> c & 1u) {
            if (d + 1 <= level)
                *usePoint = true;  // the texture is no finer here than the footprint
            else
                s.decoder.decode(block.leaf(at.node, c), out);
            return Status::ok();
        }
        if (d + 1 > m_top) {
            if (!s.interiorChild(&block, at.node, c, d, m_path[size_t(d) + 1])) {
                m_top = -1;
                return s.failure;
            }
            m_top = d + 1;
        }
    }
}

}  // namespace octex::lookup
