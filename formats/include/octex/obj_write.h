// Writing a polygon cage as a Wavefront OBJ (octex-sample-asset --cage): the
// reader's format (scene_read.h), polygons, UVs and subdivision tags kept.
#pragma once

#include <string>

#include "octex/status.h"
#include "octex/subdivision.h"

namespace octex {

/// Writes `cage` to `objPath` (DIR/NAME.obj) and DIR/NAME.mtl: `v` lines with
/// 9 significant digits, `vt` for UV set 0 when there is one (v flipped: OBJ's
/// v points up), one `f` line per face (`v/vt`, 1-based), a `t crease 2/1/0 a
/// b sharpness` per crease and a `t corner 1/1/0 v sharpness` per corner
/// (0-based vertex indices), and one material whose map_Kd is `mapFileName`
/// (a file beside the OBJ: the caller writes it). Each file is written
/// atomically (output_file.h). InvalidArgument: a UV set with another corner
/// count; Io: a file cannot be written.
Status writeObjCage(const PolygonCage& cage, const std::string& objPath, const std::string& mapFileName);

}  // namespace octex
