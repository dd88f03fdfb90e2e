#pragma once
// Moved to the data-set layer: include "posegeo/dataset/frame_selection.hpp". This
// forwarding header stays for one release.
#include "posegeo/dataset/frame_selection.hpp"
