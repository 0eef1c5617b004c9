#pragma once
#include "scanmend/core/progress.h"

namespace scanmend::cli {

/// A progress bar on stderr ("normals  [#####     ]  52%"), redrawn at most every 100 ms and
/// finished with a newline when a stage reaches 100 %. Call only when stderr is a TTY.
ProgressCallback make_terminal_progress();

}  // namespace scanmend::cli
