#pragma once
// holes.json, the file `scanmend detect` writes and `scanmend fill --holes` reads:
//   {"points": N, "spacing": s, "cell_size": c,
//    "holes": [{"id": 0, "center": [x, y, z], "radius": r, "normal": [..], "area": a,
//               "confidence": c, "closed": true, "boundary": [i, ...]}],
//    "border": [i, ...]}
// Point indices are in the input file's vertex order (PointCloud::source_index); `boundary`
// lists the rim in loop order when the hole's rim is closed.

#include <string>
#include <string_view>

#include "scanmend/detect/detect_holes.h"

namespace scanmend {

/// The holes and border of `result` as holes.json text; `cloud` is the cloud they were detected
/// on (its source_index maps indices to file order).
std::string holes_to_json(const HoleDetectionResult& result, const PointCloud& cloud);

/// Reads holes.json text back into a result for `cloud` (the same input file, read the same
/// way): file indices are mapped back to cloud indices. Only the holes, the border, the spacing
/// and the cell size are filled. Throws InputError naming `name` when the text is not valid
/// holes.json, or refers to a point the cloud does not have or to a different point count.
HoleDetectionResult holes_from_json(std::string_view text, const PointCloud& cloud,
                                    const std::string& name);

}  // namespace scanmend
