// The camera JSON file (formats/camera/SPEC.md, DESIGN.md §12): read, parse, write.
//
// A camera file is one JSON object with exactly the keys position, target, up
// (arrays of 3 numbers), yfov_deg (number), width, height (integers) and,
// for an orthographic camera, ortho_height (number). Anything else — an
// unknown or repeated key, a wrong type, a value Camera::validate() refuses —
// is refused with Errc::InvalidData and a one-line message naming the file and
// the key. cameraJson() writes the canonical form: keys sorted, one per line,
// doubles in the shortest form that reads back to the same bits, so
// parseCamera(cameraJson(c)) == c exactly and equal cameras give equal bytes.
#pragma once

#include <cstddef>
#include <string>

#include "octex/camera.h"
#include "octex/status.h"

namespace octex {

/// The largest camera file readCamera() reads (a canonical one is about 200 bytes).
constexpr size_t kMaxCameraFileBytes = 1 << 20;

/// Parses camera JSON text. `name` (usually the path) starts every error message.
/// InvalidData for malformed JSON, a missing, unknown or repeated key, a wrong
/// type, or a camera that Camera::validate() refuses.
Result<Camera> parseCamera(const std::string& json, const std::string& name);

/// Reads and parses the camera file at `path`. Io when it cannot be opened or
/// read (or is a directory); InvalidData when it is larger than
/// kMaxCameraFileBytes or parseCamera() refuses it.
Result<Camera> readCamera(const std::string& path);

/// The canonical JSON of a camera, ending in a newline. ortho_height appears
/// only for an orthographic camera. Precondition: camera.validate() is ok
/// (a non-finite number has no JSON form).
std::string cameraJson(const Camera& camera);

/// Writes cameraJson(camera) to `path` through an OutputFile (output_file.h):
/// a failure leaves no file.
/// InvalidArgument when the camera does not validate(), Io when writing fails.
Status writeCamera(const Camera& camera, const std::string& path);

}  // namespace octex
