#pragma once
// Moved to the data-set layer: include "posegeo/dataset/pose_set.hpp". This
// forwarding header stays for one release.
#include "posegeo/dataset/pose_set.hpp"
